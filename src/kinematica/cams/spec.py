"""The cam file (YAML or JSON): what a cam description states, validated by pydantic.

```yaml
name: cycloidal rise, 3-4-5 return
units: {length: in, angle: deg, time: s}
speed: 60 rpm                 # cam speed, for the per-second SVAJ
follower: {type: roller, base_radius: 2, roller_radius: 0.5, offset: 0.25, rotation: ccw}
segments:
  - {name: rise, law: cycloidal, rise: 1, duration: 90}
  - {name: top, law: dwell, duration: 90}
  - {name: return, law: polynomial_345, fall: 1, duration: 90}
  - {name: bottom, law: dwell, duration: 90}
export: {points: 720}         # or {tolerance: 0.001 in}
```
"""

from __future__ import annotations

from typing import Literal, Union

from pydantic import BaseModel, ConfigDict, Field

from ..model.spec import UnitsSpec

Quantity = Union[float, str]


class _Spec(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class ConditionsSpec(_Spec):
    """Boundary conditions of a polynomial segment: displacement and its derivatives per cam angle."""

    s: Quantity | None = Field(None, description="displacement (length, or angle for an oscillating follower)")
    v: Quantity | None = Field(None, description="dS/dtheta, e.g. '0.1 in/deg'")
    a: Quantity | None = Field(None, description="d²S/dtheta², e.g. '0 in/deg**2'")
    j: Quantity | None = Field(None, description="d³S/dtheta³")


class SegmentSpec(_Spec):
    """One segment of the follower motion program."""

    name: str | None = None
    law: str = Field(
        description="dwell, uniform_velocity, parabolic, simple_harmonic, cycloidal, polynomial_345, "
        "polynomial_4567, modified_trapezoid, modified_sine, or polynomial"
    )
    duration: Quantity = Field(description="cam angle of the segment")
    rise: Quantity | None = None
    fall: Quantity | None = None
    start: ConditionsSpec | None = Field(None, description="polynomial: conditions at the start")
    end: ConditionsSpec | None = Field(None, description="polynomial: conditions at the end")


class FollowerSpec(_Spec):
    """The follower and the cam's size and sense of rotation."""

    type: Literal["knife_edge", "roller", "flat_face", "oscillating_roller", "oscillating_flat_face"] = "roller"
    base_radius: Quantity
    roller_radius: Quantity | None = None
    offset: Quantity = 0.0
    pivot_distance: Quantity | None = None
    arm_length: Quantity | None = None
    face_offset: Quantity = 0.0
    rotation: Literal["ccw", "cw"] = "ccw"


class ExportSpec(_Spec):
    """How the profile is written for manufacturing."""

    points: int | None = Field(None, ge=8, le=10_000_000, description="number of points of the exported profile")
    tolerance: Quantity | None = Field(None, description="largest chord deviation (length); overrides points")
    formats: list[Literal["csv", "dxf", "svg"]] = ["csv", "dxf", "svg"]


class CamFileSpec(_Spec):
    """A disk cam: its motion program, follower and outputs."""

    name: str = "cam"
    description: str = ""
    units: UnitsSpec = UnitsSpec()
    speed: Quantity = Field(1.0, description="cam speed (angular velocity), e.g. '60 rpm'")
    follower: FollowerSpec
    segments: list[SegmentSpec] = Field(min_length=1)
    steps: int = Field(721, ge=16, le=1_000_000, description="cam angles sampled for tables and plots")
    positions: int = Field(4, ge=0, le=36, description="follower positions drawn on the profile picture")
    export: ExportSpec = ExportSpec()
