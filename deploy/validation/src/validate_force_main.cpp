// vdr-validate-force: the paper's section 7.1 force validation. Runs the
// experiment, writes the samples (CSV), the summary (markdown) and the
// figures like Fig. 7 and 8 (SVG), prints the summary; exits non-zero when a
// bar is missed (1) or the experiment cannot run (2).

#include <vdr/service/package_path_option.hpp>
#include <vdr/validation/force_validation.hpp>
#include <vdr/validation/mujoco_validation.hpp>
#include <vdr/validation/report.hpp>

#include <CLI/CLI.hpp>

#include <cmath>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

namespace {

constexpr const char* kProgram = "vdr-validate-force";
constexpr double kPi = 3.14159265358979323846;

void progress(const std::string& line) { std::cerr << '[' << kProgram << "] " << line << '\n'; }

}  // namespace

int main(int argc, char** argv) {
  using namespace vdr::validation;
  ExperimentConfig config = default_config(VDR_MODELS_DIR);
  std::string out_dir = "docs/validation";
  double peak_penetration_mm = config.peak_penetration_m * 1e3;
  double d_max_mm = config.impact.full_damping_depth_m * 1e3;
  double tilt_deg = 0.0;
  bool sensitivity = false;
  bool mujoco = false;
  MujocoConfig mujoco_config;
  double mujoco_step_ms = mujoco_config.timestep_s * 1e3;

  CLI::App app{
      "Force validation of the paper's section 7.1: the middle finger presses into a "
      "fixed 10 mm sphere and withdraws; the virtual force (eq. 1-8, paper and exact "
      "deformation modes, with and without m) is compared with an ADAMS-style IMPACT "
      "reference on the exact penetration and its exact rate. Writes force_samples.csv, "
      "force_summary.md, fig7_normal_force.svg, fig8_total_force.svg and "
      "force_trajectory.svg to --out. Exit status 1 when a bar is missed.",
      kProgram};
  app.add_option("--out", out_dir, "Output folder (created if absent)")->capture_default_str();
  app.add_option("--hand", config.hand_urdf, "Hand URDF")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  app.add_option("--finger", config.finger,
                 "Finger that presses: its tip is the hand description's fingertip of this finger "
                 "(<hand>.hand.yaml, docs/hand_model.md)")
      ->capture_default_str();
  app.add_option("--mcp-joint", config.mcp_joint,
                 "Joint moved from --mcp-rest to --mcp-peak (default <finger>_mcp)");
  app.add_option("--pip-joint", config.pip_joint,
                 "Joint moved from --pip-rest to --pip-peak (default <finger>_pip)");
  vdr::service::add_package_path_option(app);
  app.add_option("--object", config.object_urdf, "Sphere URDF")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  app.add_option("--duration", config.duration_s, "Trajectory duration T, s")
      ->capture_default_str();
  app.add_option("--step", config.step_s, "Sampling step t, s")->capture_default_str();
  app.add_option("--mcp-rest", config.mcp_rest_rad, "MCP at rest, rad")->capture_default_str();
  app.add_option("--mcp-peak", config.mcp_peak_rad, "MCP at the deepest press, rad")
      ->capture_default_str();
  app.add_option("--pip-rest", config.pip_rest_rad, "PIP at rest, rad")->capture_default_str();
  app.add_option("--pip-peak", config.pip_peak_rad, "PIP at the deepest press, rad")
      ->capture_default_str();
  app.add_option("--peak-penetration", peak_penetration_mm, "Largest penetration, mm")
      ->capture_default_str();
  app.add_option("--d-max", d_max_mm, "IMPACT full-damping penetration d_max, mm")
      ->capture_default_str();
  app.add_option("--tilt", tilt_deg,
                 "Tilt of the sphere's +x axis (eq. 2) away from the approach, degrees")
      ->capture_default_str();
  app.add_flag(
      "--sensitivity", sensitivity,
      "Also run the sensitivity table (one change of the experiment at a time) and write "
      "force_sensitivity.md (with --mujoco also mujoco_sensitivity.md); the exit status stays "
      "that of the main run");
  app.add_flag("--mujoco", mujoco,
               "Also run the same press in MuJoCo (contact solref = (-k, -b), constant "
               "impedance), compare its normal force with the reference and the virtual f, and "
               "write mujoco_samples.csv, mujoco_summary.md and fig7_mujoco.svg; exit status 1 "
               "also when its bar is missed");
  app.add_option("--mujoco-step", mujoco_step_ms, "MuJoCo time step, ms (divides --step)")
      ->capture_default_str();
  app.add_option("--mujoco-inertia", mujoco_config.contact_inertia_kg,
                 "1/R of MuJoCo's contact row, kg: the weight of the penetration's acceleration "
                 "in MuJoCo's force; 0: solref = (-k, -b) exactly as given, 1/R then follows")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  config.peak_penetration_m = peak_penetration_mm * 1e-3;
  config.impact.full_damping_depth_m = d_max_mm * 1e-3;
  config.paper_axis_tilt_rad = tilt_deg * kPi / 180.0;
  mujoco_config.timestep_s = mujoco_step_ms * 1e-3;

  try {
    MujocoResult mujoco_result;
    if (mujoco) mujoco_result = run_mujoco_validation(config, mujoco_config, progress);
    const ExperimentResult result =
        mujoco ? mujoco_result.force : run_force_validation(config, progress);
    const std::filesystem::path dir(out_dir);
    std::filesystem::create_directories(dir);
    const std::string summary = summary_markdown(result);
    const auto write = [&dir](const std::string& name, const std::string& text) {
      const std::string path = (dir / name).string();
      write_text_file(path, text);
      progress("wrote " + path);
    };
    write("force_samples.csv", samples_csv(result));
    write("force_summary.md", summary);
    write("fig7_normal_force.svg", vdr::plot::render_svg(normal_force_figure(result)));
    write("fig8_total_force.svg", vdr::plot::render_svg(total_force_figure(result)));
    write("force_trajectory.svg", vdr::plot::render_svg(trajectory_figure(result)));
    std::cout << summary;
    if (mujoco) {
      const std::string mujoco_summary = mujoco_summary_markdown(mujoco_result);
      write("mujoco_samples.csv", mujoco_samples_csv(mujoco_result));
      write("mujoco_summary.md", mujoco_summary);
      write("fig7_mujoco.svg", vdr::plot::render_svg(mujoco_force_figure(mujoco_result)));
      std::cout << '\n' << mujoco_summary;
    }

    if (sensitivity) {
      std::vector<std::pair<Variation, ExperimentResult>> runs;
      for (Variation& variation : sensitivity_variations(config)) {
        progress("sensitivity: " + variation.name);
        ExperimentResult run = run_force_validation(variation.config);
        runs.emplace_back(std::move(variation), std::move(run));
      }
      if (mujoco) {
        std::vector<std::pair<MujocoVariation, MujocoResult>> mujoco_runs;
        for (MujocoVariation& variation : mujoco_sensitivity_variations(config, mujoco_config)) {
          progress("MuJoCo sensitivity: " + variation.name);
          MujocoResult run = run_mujoco_validation(variation.config, variation.mujoco);
          mujoco_runs.emplace_back(std::move(variation), std::move(run));
        }
        const std::string mujoco_table = mujoco_sensitivity_markdown(mujoco_runs);
        write("mujoco_sensitivity.md",
              "# Force validation: MuJoCo reference, sensitivity\n\nOne change at a time; "
              "MuJoCo's normal force against the IMPACT reference and the virtual f (paper "
              "mode, with m).\n\n" +
                  mujoco_table);
        std::cout << '\n' << mujoco_table;
      }
      const std::string table = sensitivity_markdown(runs);
      write("force_sensitivity.md",
            "# Force validation: sensitivity\n\nOne change of the experiment at a time; the "
            "errors are those of the virtual force with the inertial term m x_ddot.\n\n" +
                table);
      std::cout << '\n' << table;
    }

    int missed = 0;
    for (const Bar& bar : evaluate_bars(result)) missed += bar.passed ? 0 : 1;
    if (mujoco && !mujoco_bar_met(mujoco_result)) ++missed;
    if (missed > 0) {
      progress(std::to_string(missed) + " bar(s) missed");
      return 1;
    }
    progress("all bars met");
    return 0;
  } catch (const std::exception& e) {
    progress(std::string("error: ") + e.what());
    return 2;
  }
}
