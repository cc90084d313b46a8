#!/usr/bin/env bash
# Regenerates Documentation/convergence: error against run time of every sampling configuration
# on the three scenes (the reference: each strategy x sequence x adaptive, the paper's estimator,
# the focus-warp lobe sampler and MIS compensation; the GPU: the paper's unbiased samplers and
# the default), and the denoiser against the default on each scene (NAME-denoised). About half
# an hour on two cores; `convergence.sh denoised` redoes only the denoiser's (about 8 minutes).
# Run from the repository root after a build.
set -euo pipefail
tool="xvfb-run -a build/bin/mcvolume-convergence"
out=Documentation/convergence
configs=paper
for strategy in paper bsdf environment mis; do
  for sequence in random sobol; do
    configs+=",$strategy-$sequence,$strategy-$sequence-adaptive"
  done
done
configs+=",mis-sobol-adaptive-focus,mis-sobol-adaptive-compensated"
gpu=paper-random,mis-sobol-adaptive
default=mis-sobol-adaptive-compensated
denoiser() {
  $tool "$@" --renderers reference --configs $default --denoise $default
}
denoiser --name skin-and-bone-denoised --out $out --size 128 --max-iterations 32 --reference-iterations 512
denoiser --scene Examples/Scenes/cthead-grace.json --name cthead-grace-denoised --out $out --size 128 \
  --max-iterations 8 --reference-iterations 128
denoiser --scene Examples/Scenes/engine-venice.json --name engine-venice-denoised --out $out --size 128 \
  --max-iterations 8 --reference-iterations 160
[ "${1:-}" = denoised ] && exit 0
$tool --name skin-and-bone --out $out --size 128 --max-iterations 32 --reference-iterations 512 \
  --configs "$configs" --gpu-configs "$gpu"
$tool --scene Examples/Scenes/cthead-grace.json --name cthead-grace --out $out --size 128 \
  --max-iterations 8 --reference-iterations 128 --configs "$configs" --gpu-configs "$gpu"
$tool --scene Examples/Scenes/engine-venice.json --name engine-venice --out $out --size 128 \
  --max-iterations 8 --reference-iterations 160 --configs "$configs" --gpu-configs "$gpu"
