from ttcbench.testing import segmenter_conformance
from ttcbench_segmenters import ColorSegmenter, ContourSegmenter

test_color = segmenter_conformance(ColorSegmenter, params={"dimension": "height",
                                                           "open_px": 5})
test_contour = segmenter_conformance(ContourSegmenter, params={"threshold": "otsu"},
                                     color="blue", shape="box")
