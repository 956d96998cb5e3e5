# `jamscope analyse` of a simulated layer (the committed smoke dump of notebooks_data) and
# `jamscope layer-image` of its own layer_render.png give the same empty area within 0.5
# point, and within 1 point after a blur of 2 px with the sharp render as --blur-reference;
# a bad photo or option leaves no output folder.
set -u
jamscope=$1; dump=$2; dir=$3
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$dir" && mkdir -p "$dir" || exit 1
"$jamscope" analyse "$dump" --out "$dir/analysis" > "$dir/analyse.txt" 2>&1 || { cat "$dir/analyse.txt"; fail "analyse"; }
px=$(python3 -c "import json; print(json.load(open('$dir/analysis/summary.json'))['layer']['render']['pixel_size'])")
"$jamscope" layer-image "$dir/analysis/layer_render.png" --pixel-size "$px" --out "$dir/image" > "$dir/image.txt" 2>&1 ||
  { cat "$dir/image.txt"; fail "layer-image"; }
cat "$dir/image.txt"
python3 - "$dir" <<'PY' || exit 1
import json, sys
d = sys.argv[1]
a = json.load(open(f"{d}/analysis/summary.json"))["layer"]["empty_area_fraction"]
i = json.load(open(f"{d}/image/summary.json"))["layer"]["empty_area_fraction"]
print(f"analyse {100 * a:.2f} %, layer-image of its render {100 * i:.2f} %")
raise SystemExit(0 if abs(a - i) <= 0.005 else 1)
PY
# The render blurred by a Gaussian of 2 px, measured with the sharp render as --blur-reference:
# within 1 point of the analysis, the calibration in summary.json; a sharp photo skips it.
/usr/bin/python3 - "$dir/analysis/layer_render.png" "$dir/blurred.png" <<'PY' || exit 1
import sys
import numpy as np
from PIL import Image
a = np.asarray(Image.open(sys.argv[1]).convert("L"), dtype=float)
x = np.arange(-8, 9); k = np.exp(-0.5 * (x / 2.0) ** 2); k /= k.sum()
pad = np.pad(a, 8, mode="reflect")
pad = np.apply_along_axis(lambda r: np.convolve(r, k, mode="same"), 1, pad)
pad = np.apply_along_axis(lambda c: np.convolve(c, k, mode="same"), 0, pad)
Image.fromarray(np.clip(np.rint(pad[8:-8, 8:-8]), 0, 255).astype(np.uint8)).save(sys.argv[2])
PY
"$jamscope" layer-image "$dir/blurred.png" --pixel-size "$px" --blur-reference "$dir/analysis/layer_render.png" \
  --out "$dir/calibrated" > "$dir/calibrated.txt" 2>&1 || { cat "$dir/calibrated.txt"; fail "layer-image --blur-reference"; }
cat "$dir/calibrated.txt"
/usr/bin/python3 - "$dir" <<'PY' || exit 1
import json, sys
d = sys.argv[1]
a = json.load(open(f"{d}/analysis/summary.json"))["layer"]["empty_area_fraction"]
s = json.load(open(f"{d}/calibrated/summary.json"))
i, r = s["layer"]["empty_area_fraction"], s["choices"]["blur_reference"]
print(f"blurred render with the sharp one as reference: {100 * i:.2f} % (analyse {100 * a:.2f} %), level shift {r['level_shift']:+.4f}")
assert abs(s["choices"]["deblur_sigma_px"] - 2.0) < 0.4 and "level_shift" in r and r["rounds"] >= 1, r
raise SystemExit(0 if abs(a - i) <= 0.01 else 1)
PY
"$jamscope" layer-image "$dir/analysis/layer_render.png" --pixel-size "$px" --blur-reference "$dir/blurred.png" \
  --out "$dir/sharp-ref" > "$dir/sharp-ref.txt" 2>&1 || { cat "$dir/sharp-ref.txt"; fail "layer-image of a sharp photo with a reference"; }
grep -q "blur reference not used: the photo was not deconvolved" "$dir/sharp-ref.txt" || { cat "$dir/sharp-ref.txt"; fail "a sharp photo did not skip the calibration"; }
printf 'not an image\n' > "$dir/notimage.png"
"$jamscope" layer-image "$dir/analysis/layer_render.png" --pixel-size "$px" --blur-reference "$dir/notimage.png" \
  --out "$dir/bad-ref" > "$dir/bad-ref.txt" 2>&1 && fail "a reference that is no image was accepted"
grep -q "notimage.png: not an image OpenCV can read" "$dir/bad-ref.txt" || { cat "$dir/bad-ref.txt"; fail "no clear message for a bad reference"; }
[ -e "$dir/bad-ref" ] && fail "bad-ref: an output folder was written"
# Bad input: each message names what is wrong, and nothing is written.
printf 'not an image\n' > "$dir/text.png"
"$jamscope" layer-image "$dir/text.png" --pixel-size 5e-6 --out "$dir/bad1" > "$dir/bad1.txt" 2>&1 && fail "a text file was read as an image"
grep -q "text.png: not an image OpenCV can read" "$dir/bad1.txt" || { cat "$dir/bad1.txt"; fail "no clear message for a text file"; }
"$jamscope" layer-image "$dir/analysis/layer_render.png" --pixel-size 0 --out "$dir/bad2" > "$dir/bad2.txt" 2>&1 && fail "pixel size 0 accepted"
grep -q -- "--pixel-size: expected a finite length > 0" "$dir/bad2.txt" || { cat "$dir/bad2.txt"; fail "no clear message for --pixel-size 0"; }
"$jamscope" layer-image "$dir/analysis/layer_render.png" --pixel-size 5e-6 --roi 0,0,5000,10 --out "$dir/bad3" > "$dir/bad3.txt" 2>&1 && fail "ROI outside accepted"
grep -q -- "--roi: expected" "$dir/bad3.txt" || { cat "$dir/bad3.txt"; fail "no clear message for the ROI"; }
for b in bad1 bad2 bad3; do [ -e "$dir/$b" ] && fail "$b: an output folder was written"; done
echo "PASS: layer-image of the render agrees"
