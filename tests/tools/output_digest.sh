#!/usr/bin/env bash
# Digest of the outputs a refactor must not change: `fly` of every shipped scenario, `batch`
# campaigns (20 runs of paper_balloon_15ms, 6 of moving_target, the first 6 cells of
# offset_sweep), `verify` and `particle` of the shipped network, `train` of the small test
# config (LibTorch), an 8-frame `dataset` with `detection` on it (HSV and the learned detector)
# and a `snapshot`. Prints one "sha256  file" line per output file, with the source tree's path
# replaced by <tree> and wall-clock fields removed, so the digests of two builds can be diffed:
#
#   tests/tools/output_digest.sh OLD_TREE OLD_BUILD/bin/interceptsim /tmp/old > old.txt
#   tests/tools/output_digest.sh NEW_TREE NEW_BUILD/bin/interceptsim /tmp/new > new.txt
#   diff old.txt new.txt && echo identical
#
# TREE is the checkout the binary was built from (its scenario and policy files are used).
# A command that fails is listed as "exit N  command" (its exit code is part of the digest).
set -euo pipefail
if [ $# -ne 3 ]; then
  echo "usage: $0 TREE CLI OUT_DIR" >&2
  exit 2
fi
tree=$(cd "$1" && pwd)
cli=$2
out=$3
rm -rf "$out"
mkdir -p "$out"
failures=()
run() {  # run NAME ARGS...: the CLI with ARGS, its output in $out/NAME.log
  local name=$1
  shift
  "$cli" "$@" > "$out/$name.log" 2>&1 || failures+=("exit $?  $name")
}
for f in "$tree"/scenarios/*.yaml; do
  s=$(basename "$f" .yaml)
  run "fly_$s" fly "$f" --out "$out/fly_$s"
done
run batch batch "$tree/scenarios/paper_balloon_15ms.yaml" --out "$out/batch" --runs 20 --jobs 2 --no-progress
run batch_moving batch "$tree/scenarios/moving_target.yaml" --out "$out/batch_moving" --runs 6 --jobs 2 --no-progress
run batch_sweep batch "$tree/scenarios/offset_sweep.yaml" --out "$out/batch_sweep" --runs 6 --jobs 2 --no-progress
run verify verify "$tree/policy/networks/paper_ibvs.json" --out "$out/verify"
run particle particle "$tree/policy/networks/paper_ibvs.json" --out "$out/particle"
run train train "$tree/tests/policy/data/small_train.yaml" --out "$out/train/policy.json" --quiet
run dataset dataset "$tree/scenarios/detector_dataset.yaml" --frames 8 --seed 3 --jobs 2 --out "$out/dataset"
run detection_hsv detection "$out/dataset" "$tree/scenarios/paper_balloon_15ms_hsv.yaml" --split all --out "$out/detection_hsv.json"
run detection_learned detection "$out/dataset" "$tree/scenarios/paper_balloon_15ms_learned.yaml" --split all --out "$out/detection_learned.json"
run snapshot snapshot "$tree/scenarios/camera_flyby.yaml" --t 3 --out "$out/snapshot.png"
cd "$out"
find . -type f ! -name '*.log' | LC_ALL=C sort | while read -r f; do
  # The tree's path and timings (elapsed/wall/seconds/per-frame cost fields of JSON files) are
  # not results.
  sed -e "s#$tree#<tree>#g" -e "s#$out#<out>#g" "$f" |
    { case "$f" in *.json) grep -vE '"(wall_time_s|ms_per_frame|elapsed_s|seconds)":' ;; *) cat ;; esac; } |
    sha256sum | sed "s#-\$#$f#"
done
for f in "${failures[@]+"${failures[@]}"}"; do echo "$f"; done
