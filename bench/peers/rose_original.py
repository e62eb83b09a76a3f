#!/usr/bin/python3
"""Runs the original ROSE (github.com/tkucner/rose, Python) on one map image, with the peak
settings of its Orkla configuration (peak_height 0.05, smoothing on, sigma 0.5) and either its
automatic (Gaussian-mixture) threshold, as its histogram_filtering() applies it (--threshold auto,
the default), or a fixed threshold on the normalised score, as its ROSE.py applies the Orkla
filter_level 0.18 through simple_filter_map() (--threshold 0.18).

  rose_original.py --rose-dir CHECKOUT [--threshold auto|VALUE] IN.png OUT.png

IN.png: black = occupied (the original binarises by Yen's threshold; on a two-level image that is
the same split). OUT.png: the original's analysed map cropped to IN's size, occupied = black.
Prints one JSON line: threshold (on the original's raw score scale), directions, seconds.
Needs Debian's python3-numpy, -scipy, -skimage, -sklearn (and -matplotlib, -shapely for a full
checkout's helpers.py). The original's wall-segment code imports GridMapDecompose (pip only),
which filtering does not use: a stand-in module is registered when it is absent.
"""
import argparse
import json
import sys
import time
import types

parser = argparse.ArgumentParser()
parser.add_argument("--rose-dir", required=True, help="checkout of github.com/tkucner/rose")
parser.add_argument("--threshold", default="auto", help="auto (histogram_filtering) or a fixed value (simple_filter_map)")
parser.add_argument("input")
parser.add_argument("output")
args = parser.parse_args()

try:
    import GridMapDecompose  # noqa: F401
except ImportError:
    stand_in = types.ModuleType("GridMapDecompose")
    stand_in.segment_handling = types.ModuleType("GridMapDecompose.segment_handling")
    sys.modules["GridMapDecompose"] = stand_in
    sys.modules["GridMapDecompose.segment_handling"] = stand_in.segment_handling

sys.path.insert(0, args.rose_dir)
import numpy as np  # noqa: E402
from skimage import io  # noqa: E402
from skimage.util import img_as_ubyte  # noqa: E402
from fft_structure_extraction import FFTStructureExtraction  # noqa: E402

grid_map = img_as_ubyte(io.imread(args.input, as_gray=True))
start = time.process_time()
rose = FFTStructureExtraction(grid_map, peak_height=0.05, smooth=True, sigma=0.5)
rose.process_map()
if len(rose.comp) == 0:
    out = rose.binary_map.copy()  # no direction: the original has no score, nothing is removed
    threshold = None
elif args.threshold == "auto":
    rose.histogram_filtering()
    out = rose.analysed_map
    threshold = float(rose.quality_threshold)
else:
    threshold = float(args.threshold)
    rose.simple_filter_map(threshold)
    out = rose.analysed_map
seconds = time.process_time() - start
h, w = grid_map.shape[:2]
io.imsave(args.output, np.where(out[:h, :w], 0, 255).astype(np.uint8), check_contrast=False)
print(json.dumps({"threshold": threshold, "directions": len(rose.comp), "cpu_s": seconds}))
