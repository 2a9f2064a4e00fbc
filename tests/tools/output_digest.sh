#!/usr/bin/env bash
# Digest of the outputs a refactor must not change: `fly` of velocity_step, paper_balloon_15ms and
# camera_flyby, a 20-run `batch` of paper_balloon_15ms, and `verify` and `particle` of the shipped
# network. Prints one "sha256  file" line per output file, with the source tree's path replaced
# by <tree> and wall-clock fields removed, so the digests of two builds can be diffed:
#
#   tests/tools/output_digest.sh OLD_TREE OLD_BUILD/bin/interceptsim /tmp/old > old.txt
#   tests/tools/output_digest.sh NEW_TREE NEW_BUILD/bin/interceptsim /tmp/new > new.txt
#   diff old.txt new.txt && echo identical
#
# TREE is the checkout the binary was built from (its scenario and policy files are used).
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
for s in velocity_step paper_balloon_15ms camera_flyby; do
  "$cli" fly "$tree/scenarios/$s.yaml" --out "$out/fly_$s" > "$out/fly_$s.log" 2>&1
done
"$cli" batch "$tree/scenarios/paper_balloon_15ms.yaml" --out "$out/batch" --runs 20 --jobs 2 > "$out/batch.log" 2>&1
"$cli" verify "$tree/policy/networks/paper_ibvs.json" --out "$out/verify" > "$out/verify.log" 2>&1
"$cli" particle "$tree/policy/networks/paper_ibvs.json" --out "$out/particle" > "$out/particle.log" 2>&1
cd "$out"
find . -type f ! -name '*.log' | LC_ALL=C sort | while read -r f; do
  # The tree's path and timings (elapsed/wall/seconds fields of JSON files) are not results.
  sed -e "s#$tree#<tree>#g" "$f" |
    { case "$f" in *.json) grep -v '"wall_time_s":' ;; *) cat ;; esac; } |
    sha256sum | sed "s#-\$#$f#"
done
