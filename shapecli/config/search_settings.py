"""The task file's ``search`` section: how the design search judges a candidate (thesis
§9.2: producing a contact normal is not exerting enough force). Read by ``shapecli synth``
only; a task without free parameters ignores it."""

from __future__ import annotations

from pydantic import Field

from shapecli.config.types import Strict

__all__ = ["SearchSettingsModel"]


class SearchSettingsModel(Strict):
    """What a candidate of the design search must do besides touching as planned."""

    hold: bool = Field(
        True,
        description="a candidate passes only when it holds every sampled object it screens "
        "under gravity in six directions at the simulation section's friction and grip (the "
        "holding analysis), and its holding epsilon adds to its margin; false: first "
        "contact alone",
    )
    simulate: bool = Field(
        True,
        description="with hold: the best candidates are also closed on in MuJoCo (`shapecli "
        "simulate`, each grasp's smallest, middle and largest object) before one is chosen, "
        "when the sim extra is installed",
    )
