#pragma once
// Output of the force validation: the samples as CSV, the summary as a
// markdown table, and figures like the paper's Fig. 7 and 8 as SVG.

#include <vdr/plot/plot.hpp>
#include <vdr/validation/force_validation.hpp>

#include <string>
#include <utility>
#include <vector>

namespace vdr::validation {

// One row per sample; columns documented in docs/validation.md.
std::string samples_csv(const ExperimentResult& result);

// Setup, checks and the error table per variant, with the bars' verdicts.
std::string summary_markdown(const ExperimentResult& result);

// A named change of the experiment, for the sensitivity table.
struct Variation {
  std::string name;     // e.g. "d_max = 0.1 mm"
  std::string options;  // the vdr-validate-force options that reproduce it
  ExperimentConfig config;
};

// The baseline and one change at a time: the reference's d_max, the paper
// axis's alignment, the speed of the press (T), its depth and the step t.
std::vector<Variation> sensitivity_variations(const ExperimentConfig& baseline);

// One row per run: contact samples, largest penetration rate, the paper and
// exact modes' mean and largest errors (with m), and how many bars were met.
std::string sensitivity_markdown(const std::vector<std::pair<Variation, ExperimentResult>>& runs);

// Fig. 7: normal force f, virtual (both modes, with m) against the reference,
// and the error; Fig. 8: the same for the total force F = f / cos(theta).
plot::Figure normal_force_figure(const ExperimentResult& result);
plot::Figure total_force_figure(const ExperimentResult& result);
// Joint angles, exact and eq. (2) penetration, and the friction angle.
plot::Figure trajectory_figure(const ExperimentResult& result);

// Writes `text` to `path`; throws std::runtime_error naming the path when the
// file cannot be written.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace vdr::validation
