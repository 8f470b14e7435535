import tempfile
from pathlib import Path

from ttcbench import Target
from ttcbench._api.contract import check_detection
from ttcbench.testing import rendered_frame, segmenter_conformance
from ttcbench_segmenters import (
    BoxesSegmenter,
    ColorSegmenter,
    ContourSegmenter,
    DirectSegmenter,
    ExpansionSegmenter,
    KeypointsSegmenter,
)

test_color = segmenter_conformance(ColorSegmenter, params={"dimension": "height",
                                                           "open_px": 5})
test_contour = segmenter_conformance(ContourSegmenter, params={"threshold": "otsu"},
                                     color="blue", shape="box")
test_contour_default = segmenter_conformance(ContourSegmenter, color="blue", shape="box")


def _kit_detections() -> Path:
    """A MOT file with the box of the kit's rendered obstacle (as a detector would give)."""
    frame, _ = rendered_frame("red", "cylinder")
    det = check_detection(ColorSegmenter(Target(color="red")).segment(frame), "color")
    x, y, w, h = det.bbox
    path = Path(tempfile.mkdtemp(prefix="ttcbench-kit-")) / "detections.txt"
    path.write_text("".join(f"{k + 1},1,{x},{y},{w},{h},1\n" for k in range(20)))
    return path


test_boxes = segmenter_conformance(
    BoxesSegmenter, target=Target(color="red", detections=str(_kit_detections())),
    params={"track_id": 1})

_RELATIVE = {"size_on_rendered_frame": "a relative size: the absolute scale is arbitrary"}
test_keypoints = segmenter_conformance(KeypointsSegmenter, params={"detector": "sift"},
                                       expected_failures=_RELATIVE)
test_expansion = segmenter_conformance(ExpansionSegmenter, params={"preset": "ultrafast"},
                                       expected_failures=_RELATIVE)
test_direct = segmenter_conformance(DirectSegmenter, expected_failures=_RELATIVE)
