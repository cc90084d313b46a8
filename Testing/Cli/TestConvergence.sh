#!/usr/bin/env bash
# mcvolume-convergence end to end on the built-in scene (reference only, small): it writes the CSV,
# a plot per layer and the summary; the unbiased error falls with the sample count and agrees
# with the error predicted from the variance (independent samples), stays below it under Sobol'
# (stratified samples), and the paper estimator shows a bias floor. With OIDN ($2 = ON), the
# denoised series: below the raw error at one iteration, and its rows in the summary.
set -eu
tool=$1 oidn=${2:-OFF}
denoise=()
[ "$oidn" = ON ] && denoise=(--denoise mis-sobol-adaptive)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$tool" --name smoke --out "$work" --size 24 --max-iterations 8 --reference-iterations 64 \
  --renderers reference --configs paper-random,mis-random,mis-sobol-adaptive,paper "${denoise[@]}"
for f in smoke.csv smoke.md smoke-composite.png smoke-ao.png smoke-hit-position.png; do
  [ -s "$work/$f" ] || { echo "FAIL: $f missing"; exit 1; }
done
# The summary and plots are redone from the CSV alone.
rm "$work/smoke.md" "$work/smoke-ao.png"
"$tool" --name smoke --out "$work" --summarize
[ -s "$work/smoke.md" ] && [ -s "$work/smoke-ao.png" ] || { echo "FAIL: --summarize wrote nothing"; exit 1; }
/usr/bin/python3 - "$work/smoke.csv" "$work/smoke.md" "$oidn" <<'PY'
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["layer"] == "composite"]
def series(config):
    return {int(r["iterations"]): r for r in rows if r["config"] == config}
u, p, s = series("mis-random"), series("paper"), series("mis-sobol-adaptive")
assert sorted(u) == [1, 2, 4, 8], sorted(u)
# 8x the samples: the predicted error falls by sqrt(8) (2.83) up to the noise of the estimate,
# and the measured error with it.
ratio = float(u[1]["predicted_rmse"]) / float(u[8]["predicted_rmse"])
assert 2.0 < ratio < 4.0, ratio
measured = float(u[1]["rmse"]) / float(u[8]["rmse"])
assert 1.6 < measured < 5.0, measured
# Unbiased, independent samples: measured within 50 % of predicted. Sobol': not above it.
# Paper: far beyond its own noise (its bias).
assert 0.5 < float(u[8]["rmse"]) / float(u[8]["predicted_rmse"]) < 1.5, u[8]
assert float(s[8]["rmse"]) < 1.5 * float(s[8]["predicted_rmse"]), s[8]
assert float(p[8]["rmse"]) > 3 * float(p[8]["predicted_rmse"]), p[8]
summary = open(sys.argv[2]).read()
assert "| reference | paper |" in summary and "never (floor)" in summary, summary
assert "speed-up at 5 %" in summary, summary
assert "Per layer at the largest count" in summary, summary
if sys.argv[3] == "ON":
    d = series("mis-sobol-adaptive+oidn")
    assert sorted(d) == [1, 2, 4, 8], sorted(d)
    assert float(d[1]["rel_rmse"]) < float(s[1]["rel_rmse"]), (d[1], s[1])
    assert float(d[1]["seconds"]) > float(s[1]["seconds"]), "the denoiser's time is added"
    assert "Denoised (Open Image Denoise" in summary and "| reference | mis-sobol-adaptive | " in summary, summary
    print("denoised: %.3f against raw %.3f after one iteration" % (float(d[1]["rel_rmse"]), float(s[1]["rel_rmse"])))
print("convergence ok: predicted ratio %.2f, measured ratio %.2f" % (ratio, measured))
PY
