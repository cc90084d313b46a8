#!/usr/bin/env bash
# The command-line renderer end to end: the default scene writes an EXR with every layer of the
# plan as named channels (read back by oiiotool), a PNG and a JSON report; --explain lists what is
# left out and why; a run with a report writes it atomically.
set -eu
render=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAIL: $*"; exit 1; }

"$render" --quiet --renderer reference --size 48x40 --spp 1 --report report.json
[ -s mcvolume.exr ] || fail "no mcvolume.exr"
[ -s mcvolume.png ] || fail "no mcvolume.png"
info=$(oiiotool --info -v mcvolume.exr)
echo "$info" | head -3
echo "$info" | grep -Eq "48 x +40" || fail "EXR size is not 48x40"
for channel in hit.position.X hit.normal.Z hit.gradient.Y hit.depth.Z hit.surface.Y \
    beauty.diffuse.R beauty.specular.B beauty.fresnel.Y ao.Y ao.bent.X sss.G composite.A \
    beauty.diffuse.var.R ao.var.Y sss.var.B composite.var.R R G B A; do
  echo "$info" | grep -Eq "(: |, )$channel(,|$)" || fail "channel $channel missing"
done
echo "$info" | grep -q "mcvolume/ao.samples: 4" || fail "sample count attribute missing (the main job's 4 AO rays)"
/usr/bin/python3 - <<'PY'
import json, math
r = json.load(open("report.json"))
assert r["renderer"] == "reference", r
runs = {p["pass"]: p["runs"] for p in r["plan"]}
assert all(runs[p] for p in ("first-hit", "beauty.diffuse", "beauty.specular", "ao", "sss", "composite")), runs
for layer in ("beauty.diffuse", "ao", "sss", "composite"):
    e = r["estimated_rms_error"][layer]
    assert math.isfinite(e) and e > 0, (layer, e)
assert r["passes"]["ao"]["samples_per_pixel"] == 4
assert r["hit_pixels"] > 0
print("report ok:", r["estimated_rms_error"]["composite"])
PY

# The main job: with no stopping rule the built-in scene renders until its estimated error is 5 %
# of the object's mean, well inside the 30 s bound (the full-size run takes about 12 s).
"$render" --quiet --size 96x96 --report main.json --output main.exr --png main.png
/usr/bin/python3 -c "
import json; r = json.load(open('main.json'))
assert r['volume'] == 'phantom:trabecular', r['volume']
assert r['stopped_by'] == 'target error', r['stopped_by']
assert r['target_relative_error'] == 0.05 and r['estimated_relative_error'] <= 0.05, r
assert r['iterations'] > 1, r['iterations']
print('main job: %.1f %% after %d iterations in %.1f s' % (100 * r['estimated_relative_error'], r['iterations'], r['seconds']))"

# Animations: an orbit writes numbered frames with their own seeds and cameras; a slice of the
# sequence renders the same frames; keyframes are passed through exactly.
"$render" --quiet --orbit 3 --size 16x16 --spp 1 --output orbit.exr --png orbit.png --report orbit.json --denoise off
for f in 0000 0001 0002; do
  [ -s orbit.$f.exr ] && [ -s orbit.$f.png ] && [ -s orbit.$f.json ] || fail "frame $f of the orbit missing"
done
[ ! -e orbit.0003.exr ] || fail "an orbit of 3 frames wrote a fourth"
/usr/bin/python3 - <<'PY'
import json, math
cams = [json.load(open("orbit.%04d.json" % f))["camera"] for f in range(3)]
x0, y0, z0 = cams[0]["position"]
for f in (1, 2):  # a third of a turn about the view up (+z) through the focal point (the origin)
    a = 2 * math.pi * f / 3
    want = (x0 * math.cos(a) - y0 * math.sin(a), x0 * math.sin(a) + y0 * math.cos(a), z0)
    got = cams[f]["position"]
    assert max(abs(g - w) for g, w in zip(got, want)) < 1e-9, (f, got, want)
    assert cams[f]["focal_point"] == cams[0]["focal_point"]
print("orbit ok")
PY
"$render" --quiet --orbit 3 --frames 1:2 --size 16x16 --spp 1 --output slice.exr --png none --denoise off
[ -s slice.0001.exr ] && [ ! -e slice.0000.exr ] && [ ! -e slice.0002.exr ] || fail "--frames 1:2 rendered other frames"
idiff -fail 0 -warn 0 slice.0001.exr orbit.0001.exr > /dev/null || fail "a slice's frame differs from the sequence's"
cat > path.json <<'JSON'
{"volume": {"phantom": "sphere", "dimensions": [24, 24, 24]},
 "isosurfaces": [{"value": 500, "kd": 0.7}],
 "animation": {"keyframes": [
   {"frame": 0, "position": [0, -60, 0], "focal_point": [0, 0, 0]},
   {"frame": 2, "position": [60, 0, 10], "focal_point": [1, 0, 0], "view_up": [0, 0, 1]},
   {"frame": 4, "position": [0, 60, 20], "focal_point": [0, 0, 0]}]},
 "sampling": {"iterations": 1}}
JSON
"$render" --quiet --scene path.json --size 12x12 --output path.exr --png none --report path.json.r --denoise off
/usr/bin/python3 - <<'PY'
import json
frames = [json.load(open("path.json.%04d.r" % f)) for f in range(5)]
assert [r["frame"] for r in frames] == list(range(5))
for f, key in ((0, [0, -60, 0]), (2, [60, 0, 10]), (4, [0, 60, 20])):
    p = frames[f]["camera"]["position"]
    assert max(abs(a - b) for a, b in zip(p, key)) < 1e-9, (f, p, key)
p1, p3 = frames[1]["camera"]["position"], frames[3]["camera"]["position"]
assert p1[0] > 0 and p1[1] < 0 and p3[0] > 0 and p3[1] > 0, (p1, p3)  # between its keys
print("keyframes ok:", [r["camera"]["position"] for r in frames])
PY

# A time budget renders whole iterations until it is spent (at least one) and reports them.
"$render" --quiet --size 24x24 --time-budget 0.3 --report budget.json --output budget.exr --png none
/usr/bin/python3 -c "
import json; r = json.load(open('budget.json'))
assert r['iterations'] >= 1, r['iterations']
print('time budget: %d iterations in %.2f s' % (r['iterations'], r['seconds']))"

# An opaque, non-specular scene: the plan leaves out specular and SSS and says why.
cat > opaque.json <<'JSON'
{"volume": {"phantom": "sphere", "dimensions": [24, 24, 24]},
 "isosurfaces": [{"value": 500, "kd": 0.7, "ks": 0, "kt": 0}],
 "passes": {"ao": {"rays": 0}}}
JSON
plan=$("$render" --renderer reference --scene opaque.json --explain)
echo "$plan"
echo "$plan" | grep -q "beauty.specular: left out (ks = 0 on every surface)" || fail "specular not left out"
echo "$plan" | grep -q "sss: left out (kt = 0 on every surface)" || fail "sss not left out"
echo "$plan" | grep -q "ao: left out (0 AO rays)" || fail "ao not left out"
[ ! -e mcvolume2.exr ] || fail "--explain rendered"
"$render" --quiet --scene opaque.json --size 16x16 --output opaque.exr --png none
info=$(oiiotool --info -v opaque.exr)
echo "$info" | grep -q "sss.R" && fail "a left-out pass still wrote its layer"
echo "$info" | grep -q "beauty.diffuse.R" || fail "diffuse layer missing"
# The rest of the paper's model from a scene file: two transmissive shells give a second
# subsurface layer, translucency and emission run and write their layers.
cat > layered.json <<'JSON'
{"volume": {"phantom": "skin-and-bone", "dimensions": [24, 24, 24]},
 "isosurfaces": [{"value": 500, "kt": 0.6, "q": 4}, {"value": 1500, "kt": 0.3, "q": 4}],
 "attenuation": {"emission": [[0, 0, 0, 0], [2000, 0.1, 0.05, 0]]},
 "passes": {"translucency": true, "beauty": {"diffuse": 1, "specular": 0}, "ao": {"rays": 0},
            "sss": {"primary": 1, "secondary": 1}}}
JSON
plan=$("$render" --renderer reference --scene layered.json --explain)
echo "$plan" | grep -q "^sss.1: runs (below the eye path's transmissive crossing 2" || fail "no sss.1"
echo "$plan" | grep -q "^sss.2: left out (only 2 transmissive surface(s))" || fail "sss.2 not left out"
echo "$plan" | grep -q "^translucency: runs" || fail "translucency does not run"
echo "$plan" | grep -q "^emission: runs" || fail "emission does not run"
"$render" --quiet --renderer reference --scene layered.json --size 16x16 --output layered.exr --png none
info=$(oiiotool --info -v layered.exr)
for channel in sss.1.R sss.1.var.R translucency.G emission.R; do
  echo "$info" | grep -q "$channel" || fail "layer channel $channel missing"
done
echo "$info" | grep -q "sss.2.R" && fail "sss.2 written though left out"
# mcvolume-compare: another seed agrees within the noise, another environment does not.
compare=$(dirname "$render")/mcvolume-compare
"$render" --quiet --size 32x32 --seed 1 --output s1.exr --png none
"$render" --quiet --size 32x32 --seed 2 --output s2.exr --png none
"$render" --quiet --size 32x32 --seed 2 --env color:1.2,1,1 --output s3.exr --png none
"$compare" s1.exr s2.exr || fail "another seed should agree"
if "$compare" s1.exr s3.exr > /dev/null; then fail "another environment should differ"; fi
set +e; "$compare" s1.exr nope.exr > /dev/null 2>&1; status=$?; set -e
[ $status -eq 2 ] || fail "an unreadable baseline should exit 2, not $status"
# The GPU mapper, where an OpenGL context can be made: the same layers, and its report.
# (An X-only VTK needs a display for it; a VTK built with OSMesa does not.)
if "$render" --quiet --renderer gpu --size 8x8 --explain > /dev/null 2>&1; then
  "$render" --quiet --renderer gpu --size 40x32 --report gpu.json --output gpu.exr --png gpu.png
  info=$(oiiotool --info -v gpu.exr)
  for channel in hit.depth.Z hit.normal.X beauty.diffuse.R beauty.fresnel.Y ao.Y ao.bent.var.X sss.B \
      composite.A composite.var.G; do
    echo "$info" | grep -Eq "(: |, )$channel(,|$)" || fail "GPU channel $channel missing"
  done
  /usr/bin/python3 -c "
import json; r = json.load(open('gpu.json'))
assert r['renderer'] == 'gpu', r['renderer']
assert r['estimated_rms_error']['composite'] > 0
memory = r['gpu_memory_bytes']
assert memory['targets'] >= 16 * 40 * 32 * 5 and memory['volume'] > 0 and memory['skipping'] > 0, memory
assert r['march'] == {'samples': 'filtered', 'crossings': 'stepped'}, r['march']
print('gpu report ok')"
  # --view opens the progressive viewer on the scene and keeps refining until closed.
  if [ -n "${DISPLAY:-}" ]; then
    set +e; timeout 4 "$render" --view --size 32x32 > view.log 2>&1; status=$?; set -e
    [ $status -eq 124 ] || { cat view.log; fail "--view should keep refining until closed, exited $status"; }
  fi
  # --march exact renders the same hits as the default filtered march.
  "$render" --quiet --renderer gpu --march exact --size 40x32 --output gpu-exact.exr --png none
  "$compare" gpu-exact.exr gpu.exr > /dev/null || fail "--march exact should render what the filtered march does"
  # --crossings exact finds the stepped march's surfaces on the built-in scene (its hits move
  # within the stepped march's bisection bound, towards the exact roots), and says so.
  "$render" --quiet --renderer gpu --crossings exact --size 40x32 --report gpu-crossings.json \
    --output gpu-crossings.exr --png none
  "$compare" --tolerance 5e-3 gpu-crossings.exr gpu.exr > /dev/null ||
    fail "--crossings exact should agree with the stepped march on the built-in scene"
  /usr/bin/python3 -c "
import json; assert json.load(open('gpu-crossings.json'))['march']['crossings'] == 'exact'"
  set +e; "$render" --quiet --renderer gpu --crossings bisected --size 8x8 --output bad.exr --png none 2> bad.err
  status=$?; set -e
  [ $status -eq 2 ] && grep -q "crossings" bad.err && [ ! -e bad.exr ] || fail "--crossings bisected must exit 2 naming the option"
else
  echo "no OpenGL context (an X-only VTK without DISPLAY): the GPU part of this test is skipped"
  set +e; "$render" --quiet --renderer gpu --size 8x8 --output none.exr --png none 2> gpu.err; status=$?; set -e
  [ $status -ne 0 ] && grep -q "no X display" gpu.err || fail "--renderer gpu without a display must fail clearly"
fi
echo "PASS"

# The example scenes render from any working directory: their files are found relative to the
# scene file (skipped when ../shared/data is not beside the checkout).
scenes=$(cd "$(dirname "$0")/../../Examples/Scenes" && pwd)
if [ -e "$scenes/../../../shared/data/volumes/CThead.mhd" ]; then
  for scene in "$scenes"/*.json; do
    "$render" --quiet --renderer reference --scene "$scene" --size 24x24 --spp 1 --output scene.exr \
      --png none --report scene.json || fail "example scene $scene does not render"
    /usr/bin/python3 -c "
import json; r = json.load(open('scene.json')); assert r['hit_pixels'] > 20, r['hit_pixels']
print('$(basename "$scene"):', r['hit_pixels'], 'hit pixels')"
  done
fi
