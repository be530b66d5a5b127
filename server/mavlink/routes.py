"""``/api/v1/mavlink``: the MAVLink vehicles (open, list, close) and each run's ``.tlog``."""

from __future__ import annotations

from typing import Annotated, Literal

from fastapi import APIRouter, Request, Response
from fastapi.responses import FileResponse
from pydantic import BaseModel, ConfigDict, Field

from .. import store
from ..problems import NOT_FOUND, ApiProblem
from ..routes import API_PREFIX, READ, WRITE, Db, RunId
from ..schemas import ROW_ID_MAX
from .gateway import Gateway
from .tlog import tlog_path

router = APIRouter(prefix=API_PREFIX)


class VehicleOpen(BaseModel):
    model_config = ConfigDict(extra="forbid")

    mission_id: int = Field(ge=1, le=ROW_ID_MAX)
    port: Annotated[int | None, Field(ge=1, le=65535)] = None
    system_id: Annotated[int | None, Field(ge=1, le=254)] = None
    autopilot: Literal["ardupilot", "px4"] | None = None


class MavlinkVehicle(BaseModel):
    mission_id: int
    mission_revision: int
    system_id: int
    port: int | None
    autopilot: str
    signed: bool
    armed: bool
    mode: str
    run_id: int | None = Field(description="the live run the vehicle flies")
    last_run_id: int | None
    peers: list[str]
    received: int
    sent: int
    errors: dict[str, int] = Field(description="packets refused, by reason")


class GatewayStats(BaseModel):
    uptime_s: float
    cpu_s: float = Field(description="CPU time of the gateway's loop thread")
    vehicles: int
    sent: int = Field(description="packets sent by the open vehicles")
    received: int


class MavlinkVehicleList(BaseModel):
    host: str
    gateway: GatewayStats
    items: list[MavlinkVehicle]


def _gateway(request: Request) -> Gateway:
    gateway: Gateway | None = request.app.state.mavlink
    if gateway is None:
        raise ApiProblem(404, "the MAVLink gateway is off (GLIDESTATION_MAVLINK=false)",
                         type_=NOT_FOUND)  # fmt: skip
    return gateway


@router.get("/mavlink/vehicles", dependencies=READ, tags=["mavlink"])
def list_mavlink_vehicles(request: Request) -> MavlinkVehicleList:
    gateway = _gateway(request)
    items = [MavlinkVehicle(**v) for v in gateway.list()]
    return MavlinkVehicleList(host=gateway.host, gateway=GatewayStats(**gateway.stats()),
                              items=items)  # fmt: skip


@router.post("/mavlink/vehicles", status_code=201, dependencies=WRITE, tags=["mavlink"])
def open_mavlink_vehicle(request: Request, body: VehicleOpen) -> MavlinkVehicle:
    """A MAVLink vehicle for a stored mission: disarmed at the mission's start until armed."""
    gateway = _gateway(request)
    return MavlinkVehicle(**gateway.open(body.mission_id, body.port, body.system_id,
                                         body.autopilot))  # fmt: skip


@router.delete(
    "/mavlink/vehicles/{system_id}", status_code=204, dependencies=WRITE, tags=["mavlink"]
)
def close_mavlink_vehicle(request: Request, system_id: int) -> Response:
    """Close a vehicle's endpoint (a run it flies goes on)."""
    if not _gateway(request).close(system_id):
        raise ApiProblem(404, f"no MAVLink vehicle with system id {system_id}", type_=NOT_FOUND)
    return Response(status_code=204)


@router.get(
    "/runs/{run_id}/tlog", dependencies=READ, tags=["mavlink"],
    responses={200: {"content": {"application/octet-stream": {}}}},
)  # fmt: skip
def download_tlog(request: Request, session: Db, run_id: RunId) -> FileResponse:
    """The MAVLink packets of the run's vehicle while it flew, as a ``.tlog``."""
    store.get_run(session, run_id)
    path = tlog_path(request.app.state.data_dir, run_id)
    if not path.is_file():
        raise ApiProblem(404, f"run {run_id} was not flown by a MAVLink vehicle",
                         type_=NOT_FOUND)  # fmt: skip
    return FileResponse(path, media_type="application/octet-stream",
                        filename=f"run-{run_id}.tlog")  # fmt: skip
