"""What the API reads and writes (pydantic), apart from the database models.

Mission and vehicle documents themselves are the mission layer's and sim_core's schemas
(``glidestation.mission/1``, ``glidestation.vehicle/1``), validated by those layers so that
their error paths are the same here as on the command line.
"""

from __future__ import annotations

from datetime import datetime
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

# integer keys and revisions on SQLite and PostgreSQL alike; larger ones are refused, not overflowed
ROW_ID_MAX = 2**31 - 1
MissionDocument = dict[str, Any]
VehicleDocument = dict[str, Any]
ExportFormat = Literal["qgc-plan", "wpl", "json"]


class _Out(BaseModel):
    model_config = ConfigDict(from_attributes=True)


class _In(BaseModel):
    model_config = ConfigDict(extra="forbid")


class ProblemIssue(BaseModel):
    path: str = Field(description="dotted field path, [i] for list items")
    value: Any = None
    reason: str


class Problem(BaseModel):
    """RFC 9457 problem details."""

    type: str = "about:blank"
    title: str
    status: int
    detail: str
    instance: str
    issues: list[ProblemIssue] | None = None


class Health(BaseModel):
    status: Literal["ok"]
    database: Literal["ok"]


class Version(BaseModel):
    version: str
    api: str
    mission_schema: str
    vehicle_schema: str
    database_revision: str


# vehicles -------------------------------------------------------------------------------------
class VehicleSummary(BaseModel):
    name: str
    title: str
    kind: Literal["preset", "custom"]
    length_m: float
    mass_kg: float
    max_depth_m: float
    actuators: list[str]


class VehicleDetail(VehicleSummary):
    """A vehicle with every parameter and its source (``spec``)."""

    spec: dict[str, Any] = Field(description="the validated vehicle, every number with its source")
    document: VehicleDocument = Field(description="the document as written (custom: as sent)")
    revision: int | None = None
    created_at: datetime | None = None
    updated_at: datetime | None = None


class VehicleList(BaseModel):
    vehicles: list[VehicleSummary]


class VehicleUpdate(_In):
    revision: int = Field(ge=1, le=ROW_ID_MAX, description="the revision this update replaces")
    vehicle: VehicleDocument


# environments ---------------------------------------------------------------------------------
EnvironmentName = Annotated[
    str, Field(min_length=1, max_length=100, pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
]


class EnvironmentSummary(BaseModel):
    name: str
    kind: Literal["site", "stored"] = Field(description="a bundled synthetic site or stored")
    description: str
    source: str = ""
    current: Literal["none", "uniform", "layered", "time-varying"]
    has_bathymetry: bool
    density_model: Literal["constant", "teos10"]


class EnvironmentDetail(EnvironmentSummary):
    environment: dict[str, Any] = Field(description="the environment document (sim_core schema)")
    revision: int | None = None
    created_at: datetime | None = None
    updated_at: datetime | None = None


class EnvironmentList(BaseModel):
    environments: list[EnvironmentSummary]


class EnvironmentCreate(_In):
    name: EnvironmentName
    description: str = Field(default="", max_length=2000)
    environment: dict[str, Any] = Field(
        default_factory=dict, description="water, currents, seabed (default: still TEOS-10 water)"
    )


class EnvironmentUpdate(_In):
    revision: int = Field(ge=1, le=ROW_ID_MAX, description="the revision this update replaces")
    description: str = Field(default="", max_length=2000)
    environment: dict[str, Any]


class SteadyGlideRequest(_In):
    """One pair of givens, as the ``steady-glide`` command takes them."""

    glide_angle_deg: float | None = Field(default=None, allow_inf_nan=False)
    speed_mps: float | None = Field(default=None, allow_inf_nan=False)
    pitch_deg: float | None = Field(default=None, allow_inf_nan=False)
    net_buoyancy_kg: float | None = Field(default=None, allow_inf_nan=False)
    moving_mass_x_m: float | None = Field(default=None, allow_inf_nan=False)
    water_density_kgm3: float | None = Field(
        default=None, gt=900, lt=1100, description="constant density instead of TEOS-10"
    )

    @model_validator(mode="after")
    def _one_pair(self) -> SteadyGlideRequest:
        given = {k for k, v in self.model_dump().items() if v is not None} - {"water_density_kgm3"}
        pairs = (
            {"glide_angle_deg", "speed_mps"},
            {"pitch_deg", "net_buoyancy_kg"},
            {"net_buoyancy_kg", "moving_mass_x_m"},
        )
        if given not in pairs:
            raise ValueError(
                "give exactly one of: glide_angle_deg with speed_mps; pitch_deg with "
                "net_buoyancy_kg; net_buoyancy_kg with moving_mass_x_m"
            )
        return self


class SteadySpiralRequest(_In):
    net_buoyancy_kg: float = Field(allow_inf_nan=False)
    moving_mass_x_m: float = Field(allow_inf_nan=False)
    moving_mass_roll_deg: float | None = Field(
        default=None, allow_inf_nan=False, description="rotation of a rotating roll mass"
    )
    moving_mass_y_m: float | None = Field(
        default=None, allow_inf_nan=False, description="position of a lateral roll mass"
    )
    water_density_kgm3: float | None = Field(default=None, gt=900, lt=1100)

    @model_validator(mode="after")
    def _one_roll(self) -> SteadySpiralRequest:
        if (self.moving_mass_roll_deg is None) == (self.moving_mass_y_m is None):
            raise ValueError("give moving_mass_roll_deg (rotating mass) or moving_mass_y_m")
        return self


# missions -------------------------------------------------------------------------------------
class MissionSummary(_Out):
    id: int
    name: str
    vehicle: str
    revision: int
    created_at: datetime
    updated_at: datetime


class MissionOut(MissionSummary):
    mission: MissionDocument = Field(validation_alias="document")


class MissionPage(BaseModel):
    items: list[MissionSummary]
    total: int
    limit: int
    offset: int


class MissionUpdate(_In):
    revision: int = Field(ge=1, le=ROW_ID_MAX, description="the revision this update replaces")
    mission: MissionDocument


class ValidationResult(BaseModel):
    valid: Literal[True]
    name: str
    vehicle: str
    behaviours: list[str]
    max_depth_m: float
    duration_s: float
    energy_used_j: float
    battery_end_fraction: float
    warnings: list[str]


# runs -----------------------------------------------------------------------------------------
RunSpeed = Literal[1, 10, 100, "max"]
RunStatus = Literal[
    "queued", "running", "paused", "completed", "aborted", "failed", "stopped", "interrupted"
]


class RunStart(_In):
    speed: RunSpeed = Field(default="max", description="times real time, or as fast as possible")


class RunSpeedChange(_In):
    speed: RunSpeed


class RunSummary(BaseModel):
    id: int
    mission_id: int
    mission_revision: int
    status: RunStatus
    reason: str
    speed: RunSpeed
    sim_time_s: float
    progress: float = Field(description="fraction of the planned duration flown (1: completed)")
    created_at: datetime
    started_at: datetime | None
    finished_at: datetime | None


class RunOut(RunSummary):
    summary: dict[str, Any] | None = Field(description="distance, energy, dives… once finished")
    events: list[dict[str, Any]] = Field(description="mission events so far, oldest first")
    mission: MissionDocument = Field(description="the mission as it was when the run started")


class RunPage(BaseModel):
    items: list[RunSummary]
    total: int
    limit: int
    offset: int


# telemetry ------------------------------------------------------------------------------------
class TelemetrySeries(BaseModel):
    run_id: int
    start_s: float | None
    end_s: float | None
    every_s: float | None = Field(description="further decimation of the stored samples")
    count: int
    columns: dict[str, list[float | str | None]] = Field(
        description="one array per column: t_s, north_m, east_m, depth_m, roll_deg, pitch_deg, "
        "yaw_deg, speed_mps (through the water), vertical_speed_mps (rising), battery_soc, "
        "energy_used_j, mode, then each actuator's state"
    )
