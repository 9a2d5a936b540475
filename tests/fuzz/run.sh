#!/usr/bin/env bash
# Builds the fuzz tree (preset "fuzz": clang++, libFuzzer, ASan, UBSan) and runs its harnesses.
# Used by `deploy/vdr fuzz` and by the fuzz_* ctest tests (tests/fuzz/CMakeLists.txt).
#
#   tests/fuzz/run.sh [--no-build] [TARGET|all] [SECONDS]   build, then fuzz TARGET (default all)
#                                                            for SECONDS each (default 20)
#   tests/fuzz/run.sh --build-only                           configure and build the tree only
#   tests/fuzz/run.sh --list                                 the targets, one a line
#
# Each run first replays the target's regression inputs (tests/fuzz/regressions/<target>/) and
# seeds (the repository's real files, tests/fuzz/corpus/<target>/) once each, then fuzzes with
# the seeds as its starting corpus (kept, with what it adds, in build/fuzz/corpus/<target>/). A
# crash, leak, UBSan finding or timeout fails the run; the input is saved under
# build/fuzz/crashes/<target>/ and its path printed. Exit status: 0 when every run found nothing,
# 1 on a finding, 2 for a bad command line.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="$ROOT/build/fuzz"
HERE="$ROOT/tests/fuzz"
# As VDR_FUZZ_TARGETS in tests/fuzz/CMakeLists.txt.
TARGETS=(urdf hand_yaml scene force_params grasp_params deployment glove_datagram glove_csv glove_yaml
         link qos viz_http viz_ws)

usage() {
  cat <<USAGE
usage: deploy/vdr fuzz [TARGET|all] [SECONDS]     (or tests/fuzz/run.sh [--no-build] ...)

Builds the libFuzzer harnesses (build/fuzz, clang++ with ASan and UBSan) and fuzzes TARGET, or
every target one after the other, for SECONDS each (default 20). A crash input is saved under
build/fuzz/crashes/<target>/; the exit status is 1 when any run found something.

targets:
  urdf            URDF loader (common/model, Model::from_urdf_string)
  hand_yaml       hand descriptions against the VDR hand (common/model, load_hand_description)
  scene           scene YAML (common/scene, load_scene)
  force_params    force parameter YAML (common/force, parse_parameters)
  grasp_params    grasp parameter YAML (common/grasp, parse_parameters)
  deployment      deployment YAML and \${VAR} expansion (deploy/launcher)
  glove_datagram  the live glove's UDP datagram (common/glove, parse_datagram)
  glove_csv       glove CSV recordings (common/glove, ReplaySource::from_csv_string)
  glove_yaml      the glove's calibration, mapping, scenario and operator YAML (common/glove)
  link            the link string (common/link, parse_link_config)
  qos             the QoS profile file check (common/dds, load_profiles_file)
  viz_http        the viewer's HTTP requests (Beast parser, StaticFileResolver)
  viz_ws          the viewer's WebSocket client messages (parse_client_op, Hub)
USAGE
}

log() { printf '[fuzz] %s\n' "$*" >&2; }

is_target() {
  local t
  for t in "${TARGETS[@]}"; do [[ "$t" == "$1" ]] && return 0; done
  return 1
}

# Presets are found in the working directory: build from the repository root.
build_tree() {
  (
    cd "$ROOT"
    if [[ ! -f "$BUILD/build.ninja" ]]; then
      log "configuring $BUILD (cmake --preset fuzz)"
      cmake --preset fuzz >/dev/null
    fi
    cmake --build --preset fuzz
  )
}

# The repository's real files a target starts from (besides tests/fuzz/corpus/<target>/).
seed_files() {
  case "$1" in
    urdf) ls "$ROOT"/deploy/models/*.urdf ;;
    hand_yaml) find "$ROOT/deploy/models" -name '*.hand.yaml' | sort ;;
    scene) ls "$ROOT"/deploy/scenes/*.yaml ;;
    force_params) echo "$ROOT/deploy/config/force.yaml" ;;
    grasp_params) echo "$ROOT/deploy/config/grasp.yaml" ;;
    deployment) ls "$ROOT"/deploy/deployments/*.yaml ;;
    glove_csv) echo "$ROOT/deploy/glove/sample_recording.csv" ;;
    glove_yaml) ls "$ROOT"/deploy/glove/*.yaml ;;
    qos) echo "$ROOT/deploy/qos/vdr_profiles.xml"; find "$ROOT/tests" -name '*.xml' | sort ;;
  esac
  if [[ -d "$HERE/corpus/$1" ]]; then find "$HERE/corpus/$1" -type f | sort; fi
}

# libFuzzer's largest input: by default the largest seed; the glove recording (58 KB) would
# make each run slow for nothing (its rows repeat one pattern).
max_len() {
  case "$1" in
    glove_csv) echo 4096 ;;
    *) echo 0 ;;
  esac
}

regression_files() {
  if [[ -d "$HERE/regressions/$1" ]]; then find "$HERE/regressions/$1" -type f | sort; fi
}

# Fuzzes one target; prints one line of figures. Returns 1 on a finding.
run_target() {
  local target="$1" seconds="$2"
  local bin="$BUILD/bin/fuzz_$target"
  local work="$BUILD/corpus/$target" crashes="$BUILD/crashes/$target/" logs="$BUILD/logs"
  [[ -x "$bin" ]] || { log "$bin is missing: build the fuzz tree first"; return 1; }
  mkdir -p "$work" "$crashes" "$logs"
  export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
  # Leaks inside third-party libraries that we cannot fix, each with its reason in the file.
  export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$HERE/lsan.supp:print_suppressions=0}"
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

  local seeds=() regressions=() file
  mapfile -t seeds < <(seed_files "$target")
  mapfile -t regressions < <(regression_files "$target")
  # Replayed once each: libFuzzer runs the files it is given and exits.
  local replay=("${regressions[@]}" "${seeds[@]}")
  if ((${#replay[@]} > 0)); then
    if ! "$bin" -timeout=10 "${replay[@]}" >"$logs/$target.replay.log" 2>&1; then
      tail -n 30 "$logs/$target.replay.log" >&2
      log "$target: a regression or seed input fails (log: $logs/$target.replay.log)"
      echo "fuzz $target: FAILED replaying ${#regressions[@]} regression and ${#seeds[@]} seed inputs"
      return 1
    fi
  fi
  for file in "${seeds[@]}"; do
    cp -f "$file" "$work/seed-$(basename "$file")"
  done

  local status=0
  local limits=()
  [[ "$(max_len "$target")" != 0 ]] && limits+=(-max_len="$(max_len "$target")")
  "$bin" -max_total_time="$seconds" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 "${limits[@]}" \
    -close_fd_mask=1 -artifact_prefix="$crashes" "$work" >"$logs/$target.log" 2>&1 || status=$?
  local runs corpus
  runs="$(sed -n 's/^stat::number_of_executed_units: *\([0-9]*\).*/\1/p' "$logs/$target.log" | tail -n 1)"
  corpus="$(find "$work" -type f | wc -l)"
  if ((status != 0)); then
    local input reason
    input="$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$logs/$target.log" | tail -n 1)"
    reason="$(grep -m 1 -E '^==[0-9]+==ERROR|runtime error|^==[0-9]+== ERROR|ALARM|out-of-memory|deadly signal|uncaught' "$logs/$target.log" || true)"
    grep -m 40 -E '^ +#[0-9]+ ' "$logs/$target.log" >&2 || true
    echo "fuzz $target: CRASH after ${runs:-?} executions: ${reason:-exit status $status}"
    echo "  input: ${input:-(none written)}; log: $logs/$target.log"
    echo "  once fixed, keep the input in tests/fuzz/regressions/$target/"
    return 1
  fi
  echo "fuzz $target: ${runs:-?} executions in $seconds s, 0 crashes" \
       "(${#regressions[@]} regression and ${#seeds[@]} seed inputs replayed, corpus $corpus inputs)"
}

main() {
  local build=1 target="all" seconds=20
  case "${1:-}" in
    --help | -h | help) usage; return 0 ;;
    --list) printf '%s\n' "${TARGETS[@]}"; return 0 ;;
    --build-only) build_tree; return 0 ;;
    --no-build) build=0; shift ;;
  esac
  if (($# > 0)); then target="$1"; shift; fi
  if (($# > 0)); then seconds="$1"; shift; fi
  if (($# > 0)); then log "unexpected argument '$1'"; usage >&2; return 2; fi
  if [[ "$target" != all ]] && ! is_target "$target"; then
    log "unknown fuzz target '$target'"
    usage >&2
    return 2
  fi
  if ! [[ "$seconds" =~ ^[1-9][0-9]*$ ]]; then
    log "SECONDS must be a whole number of seconds >= 1, got '$seconds'"
    return 2
  fi
  ((build)) && build_tree
  local list=("$target") failed=0 t
  [[ "$target" == all ]] && list=("${TARGETS[@]}")
  for t in "${list[@]}"; do
    run_target "$t" "$seconds" || failed=1
  done
  return "$failed"
}

main "$@"
