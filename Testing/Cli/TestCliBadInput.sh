#!/usr/bin/env bash
# One bad-input case of mcvolume-render: it must exit non-zero with a message naming the problem
# and leave no output file behind. Usage: TestCliBadInput.sh RENDERER CASE
set -u
render=$1
case_name=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

# A small valid MetaImage volume (uint8, 4x4x4, values 0..63) to derive bad ones from.
write_volume() { # name type dims spacing channels rawbytes-command
  cat > "$1.mhd" <<MHD
ObjectType = Image
NDims = 3
DimSize = $3
ElementSpacing = $4
ElementNumberOfChannels = $5
ElementType = $2
ElementDataFile = $1.raw
MHD
}
good_raw() { python3 -c "import sys; sys.stdout.buffer.write(bytes(range($1)))" > "$2"; }

expect=""
args=()
case "$case_name" in
  missing-file)     args=(--input "$work/nope.mhd"); expect="cannot open volume file" ;;
  missing-raw)      write_volume v MET_UCHAR "4 4 4" "1 1 1" 1; args=(--input v.mhd --iso 10); expect="cannot read volume" ;;
  components)       write_volume v MET_UCHAR "4 4 4" "1 1 1" 3; good_raw 192 v.raw; args=(--input v.mhd --iso 10); expect="3 components" ;;
  scalar-type)      write_volume v MET_LONG_LONG "2 2 2" "1 1 1" 1; head -c 64 /dev/zero > v.raw; args=(--input v.mhd --iso 0); expect="unsupported scalar type MET_LONG_LONG" ;;
  scalar-type-uint) write_volume v MET_UINT "2 2 2" "1 1 1" 1; head -c 32 /dev/zero > v.raw; args=(--input v.mhd --iso 0); expect="unsupported scalar type MET_UINT" ;;
  nan-voxel)        write_volume v MET_FLOAT "2 2 2" "1 1 1" 1
                    python3 -c "import struct,sys; sys.stdout.buffer.write(struct.pack('<8f',0,1,2,3,float('nan'),5,6,7))" > v.raw
                    args=(--input v.mhd --iso 2); expect="NaN or infinite voxel at \(0, 0, 1\)" ;;
  inf-voxel)        write_volume v MET_FLOAT "2 2 2" "1 1 1" 1
                    python3 -c "import struct,sys; sys.stdout.buffer.write(struct.pack('<8f',0,1,2,3,4,5,float('inf'),7))" > v.raw
                    args=(--input v.mhd --iso 2); expect="NaN or infinite voxel at \(0, 1, 1\)" ;;
  one-voxel)        write_volume v MET_UCHAR "1 1 1" "1 1 1" 1; good_raw 1 v.raw; args=(--input v.mhd --iso 0); expect="at least 2 along each axis" ;;
  single-slice)     write_volume v MET_UCHAR "4 4 1" "1 1 1" 1; good_raw 16 v.raw; args=(--input v.mhd --iso 3); expect="at least 2 along each axis" ;;
  zero-spacing)     write_volume v MET_UCHAR "4 4 4" "0 1 1" 1; good_raw 64 v.raw; args=(--input v.mhd --iso 10); expect="spacing must be positive" ;;
  negative-spacing) write_volume v MET_UCHAR "4 4 4" "1 -2 1" 1; good_raw 64 v.raw; args=(--input v.mhd --iso 10); expect="spacing must be positive" ;;
  iso-out-of-range) write_volume v MET_UCHAR "4 4 4" "1 1 1" 1; good_raw 64 v.raw; args=(--input v.mhd --iso 500); expect="isovalue 500 is outside the data range \[0, 63\]" ;;
  no-isovalue)      write_volume v MET_UCHAR "4 4 4" "1 1 1" 1; good_raw 64 v.raw; args=(--input v.mhd); expect="no isosurfaces" ;;
  five-surfaces)    printf '{"isosurfaces": [{"value":1},{"value":2},{"value":3},{"value":4},{"value":5}]}' > s.json
                    args=(--scene s.json); expect="1 to 4 surfaces" ;;
  malformed-json)   printf '{"camera": {"position": [1, 2,' > s.json; args=(--scene s.json); expect="is not valid JSON" ;;
  unknown-key)      printf '{"camera": {"fov": 30}}' > s.json; args=(--scene s.json); expect="'camera.fov': unknown key" ;;
  out-of-range)     printf '{"sampling": {"lobe_threshold": 1.5}}' > s.json; args=(--scene s.json); expect="'sampling.lobe_threshold': must be in" ;;
  wrong-type)       printf '{"image": {"width": "wide"}}' > s.json; args=(--scene s.json); expect="'image.width': must be an integer" ;;
  unwritable)       args=(--output "$work/no/such/dir/out.exr"); expect="does not exist or is not writable" ;;
  bad-size)         args=(--size 0x64); expect="--size must be WxH" ;;
  missing-env)      args=(--env "$work/nope.hdr"); expect="cannot open environment file" ;;
  bad-env-color)    args=(--env color:1,2); expect="three finite non-negative numbers" ;;
  unknown-phantom)  args=(--input phantom:teapot); expect="unknown phantom 'teapot'" ;;
  unbounded-target) args=(--target-error 0.01); expect="--target-error needs a bound" ;;
  bad-target)       args=(--target-error 5%x --spp 2); expect="--target-error must be a positive number or percentage" ;;
  bad-frames)       args=(--orbit 4 --frames 3:9); expect="--frames must be A:B with 0 <= A < B <= 4" ;;
  frames-no-animation) args=(--frames 0:1); expect="--frames needs an animation" ;;
  keyframe-order)   printf '{"animation": {"keyframes": [{"frame": 3, "position": [0,-90,0], "focal_point": [0,0,0]}, {"frame": 1, "position": [90,0,0], "focal_point": [0,0,0]}]}}' > s.json
                    args=(--scene s.json); expect="'animation.keyframes\\[1\\].frame': keyframes must be in increasing frame order" ;;
  keyframe-no-direction) printf '{"animation": {"keyframes": [{"frame": 0, "position": [5,5,5], "focal_point": [5,5,5]}, {"frame": 1, "position": [90,0,0], "focal_point": [0,0,0]}]}}' > s.json
                    args=(--scene s.json); expect="'animation.keyframes\\[0\\]': position and focal_point must differ" ;;
  camera-no-direction) printf '{"camera": {"position": [1,2,3], "focal_point": [1,2,3]}, "sampling": {"iterations": 1}}' > s.json
                    args=(--scene s.json); expect="the position and the focal point coincide" ;;
  orbit-no-frames)  printf '{"animation": {"orbit": 360}}' > s.json; args=(--scene s.json); expect="'animation.frames': an orbit needs its number of frames" ;;
  negative-emission) printf '{"attenuation": {"emission": [[0, 0, 0, 0], [100, 1, -2, 0]]}}' > s.json
                    args=(--scene s.json); expect="'attenuation.emission\\[1\\]': r, g and b must be in \\[0, 1e15\\]" ;;
  short-emission)   printf '{"attenuation": {"emission": [[0, 1, 1]]}}' > s.json
                    args=(--scene s.json); expect="'attenuation.emission\\[0\\]': must be a \\[scalar, r, g, b\\] point" ;;
  translucency-type) printf '{"passes": {"translucency": "yes"}}' > s.json
                    args=(--scene s.json); expect="'passes.translucency': must be true or false" ;;
  sss-layers)       printf '{"passes": {"sss": {"layers": 5}}}' > s.json
                    args=(--scene s.json); expect="'passes.sss.layers': must be an integer in \\[0, 4\\]" ;;
  *) echo "unknown case $case_name"; exit 1 ;;
esac

"$render" --quiet --size 16x16 "${args[@]}" > stdout.txt 2> stderr.txt
status=$?
cat stdout.txt stderr.txt
fail=0
if [ $status -eq 0 ]; then echo "FAIL: exit status 0 for a bad input"; fail=1; fi
if [ $status -ge 128 ]; then echo "FAIL: crashed (status $status)"; fail=1; fi
if ! grep -Eq -- "$expect" stderr.txt; then echo "FAIL: the message does not say: $expect"; fail=1; fi
if ! grep -q "^mcvolume-render: error: " stderr.txt; then echo "FAIL: no 'mcvolume-render: error:' line"; fail=1; fi
leftover=$(ls | grep -E '\.(exr|png)$|partial' || true)
if [ -n "$leftover" ]; then echo "FAIL: output left behind: $leftover"; fail=1; fi
[ $fail -eq 0 ] && echo "PASS: $case_name (exit $status)"
exit $fail
