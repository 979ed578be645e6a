"""A design file's part (design/part.py): a back offset that would fold the plate and a hub
over the working edge are refused."""

import pytest

from shapecli.config import PartModel, spec_of
from shapecli.errors import PartError
from shapecli.export import part_for_design


def test_back_offset_that_would_fold_the_plate_is_refused(design_of):
    task, design = design_of("climbing_cam")
    with pytest.raises(
        PartError,
        match=r"export.part.back_offset: 40 is not less than the "
        r"working edge's smallest radius of curvature behind it",
    ):
        part_for_design(design, spec_of(PartModel(back_offset=40)))


def test_hub_over_the_working_edge_is_refused(design_of):
    _, design = design_of("climbing_cam")
    with pytest.raises(
        PartError,
        match=r"export.part.hub_radius: the hub and web cover the "
        r"working edge",
    ):
        part_for_design(design, spec_of(PartModel(hub_radius=18, back_offset=2)))
