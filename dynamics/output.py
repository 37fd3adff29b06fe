"""The output of a run (:func:`dynamics.simulate.run`): one sample per output step, the dataset
variables it makes (SI units, long names) and the run's attributes.

The samples are kept in memory (:class:`Records`) or written as the run goes, in blocks of
:data:`SPOOL_BLOCK` samples, to a compressed NetCDF file (:class:`SpooledRecords`), so that a run's
memory does not grow with its duration (60 s at 4 kHz are about 230 MiB of samples in float32).
"""

import netCDF4
import numba
import numpy as np
import xarray as xr

from dynamics.contact.model import _FIELDS
from dynamics.stability import (
    GROWTH_FACTOR,
    GROWTH_RATE_LIMIT,
    ROUND_OFF_AMPLITUDE,
    ROUND_OFF_GROWTH_FACTOR,
    lateral_growth,
)
from dynamics.system import _NORMAL, _WHEEL_Y, N_WHEELS, SIDE_SIGN, _patch_loads, _resultants
from dynamics.vehicle import N_WHEELSETS
from dynamics.wheelset import ElasticWheelset, RigidWheelset

OUTPUT_DTYPES = ("float64", "float32")
"""Precision of the recorded samples (``dynamics.output_dtype``, default float64): float32 halves
their size (about 1 KiB per sample instead of 2; on disk, and in memory where a run keeps them),
to 7 digits."""

SPOOL_BLOCK = 4096
"""Samples [1] per block written by :class:`SpooledRecords` (about 1 s at 4 kHz), also the NetCDF
chunk length along time."""

CHUNK_CACHE_CHUNKS = 2
"""Chunks [1] of each variable that the NetCDF library may cache while a run writes them (the
block being appended and the one before): with its default cache (64 MiB per variable) the chunks
written so far stayed in memory, 764 MiB at the end of a 60 s run at 4 kHz."""

COMPRESSION = {"zlib": True, "complevel": 4, "shuffle": True}
"""Lossless compression of the numeric variables of a spooled run (that of the pipeline's files)."""


class Records:
    """Output samples of a run in arrays allocated for ``capacity`` samples at the first one: the
    run's memory grows with its output, not with a Python object per sample. ``dtype`` of the
    samples (``dynamics.output_dtype``); the time stays float64."""

    def __init__(self, built, capacity, dtype="float64"):
        self.built, self.capacity, self.dtype = built, capacity, dtype
        self.count, self.arrays = 0, None

    def append(self, sample):
        if self.arrays is None:
            self._allocate({k: np.shape(v) for k, v in sample.items()})
        for name, value in sample.items():
            self.arrays[name][self.count] = value
        self.count += 1

    def extend(self, samples):
        """Append several samples at once: ``samples`` maps each quantity to its values (n, ...)."""
        if self.arrays is None:
            self._allocate({k: np.shape(v)[1:] for k, v in samples.items()})
        n = len(samples["time"])
        for name, values in samples.items():
            self.arrays[name][self.count : self.count + n] = values
        self.count += n

    def _allocate(self, shapes):
        self.arrays = {
            k: np.empty((self.capacity,) + shape, dtype="float64" if k == "time" else self.dtype)
            for k, shape in shapes.items()
        }

    def __len__(self):
        return self.count

    def __getitem__(self, name):
        """The samples of quantity ``name`` held, (count, ...)."""
        return self.arrays[name][: self.count]

    def _held(self):
        return {k: v[: self.count] for k, v in (self.arrays or {}).items()}

    def lateral_history(self):
        """Time (n,) [s] and wheelset lateral displacements (n, 4) [m] of the samples so far."""
        if not self.count:
            return np.zeros(0), np.zeros((0, N_WHEELSETS))
        vehicle = self.built.vehicle
        lateral = [vehicle.dof(f"wheelset_{i}.lateral") for i in range(1, N_WHEELSETS + 1)]
        return self["time"], self["vehicle"][:, lateral]

    def dataset(self, output_step, extra=None):
        """The run's dataset, with its attributes (:func:`attributes`) and ``extra`` ones."""
        data, coords = variables(self.built, self._held())
        ds = xr.Dataset(data, coords=coords)
        ds.attrs.update(
            attributes(
                self.built,
                output_step,
                ds["time"].values,
                ds["wheelset_lateral"].values,
                ds["wheel_radius_deviation"].values,
            ),
            **(extra or {}),
        )
        return ds

    def close(self):
        """Release the samples (a failed run)."""
        self.arrays = None


class SpooledRecords(Records):
    """Output samples written to the NetCDF file ``path`` every :data:`SPOOL_BLOCK` samples.

    The first block creates the file through xarray (dimensions, coordinates, attributes,
    :data:`COMPRESSION`, time unlimited); the later ones are appended along time. The memory held is
    one block, whatever the run's duration."""

    def __init__(self, built, path, dtype="float64", block=None):
        super().__init__(built, block or SPOOL_BLOCK, dtype)
        self.path, self.written, self.file = path, 0, None

    def append(self, sample):
        super().append(sample)
        if self.count == self.capacity:
            self._flush()

    def extend(self, samples):
        """Append several samples, written out a block at a time."""
        n, done = len(samples["time"]), 0
        while done < n:
            part = min(n - done, self.capacity - self.count)
            super().extend({k: v[done : done + part] for k, v in samples.items()})
            done += part
            if self.count == self.capacity:
                self._flush()

    def __len__(self):
        return self.written + self.count

    def _flush(self):
        if self.count == 0:
            return
        data, coords = variables(self.built, self._held())
        if self.file is None:
            ds = xr.Dataset(data, coords=coords)
            encoding = {
                name: dict(COMPRESSION) for name, var in ds.variables.items() if np.issubdtype(var.dtype, np.number)
            }
            for name, var in ds.variables.items():
                if "time" in var.dims:
                    encoding[name]["chunksizes"] = (self.capacity,) + var.shape[1:]
            ds.to_netcdf(self.path, engine="netcdf4", unlimited_dims=["time"], encoding=encoding)
            self.file = netCDF4.Dataset(self.path, "a")
            for name, var in ds.variables.items():  # CHUNK_CACHE_CHUNKS chunks, not the default 64 MiB
                if "time" in var.dims:
                    self.file[name].set_var_chunk_cache(size=CHUNK_CACHE_CHUNKS * var[:1].nbytes * self.capacity)
        else:
            start, stop = self.written, self.written + self.count
            for name, (dims, values, _) in {**coords, **data}.items():
                if np.atleast_1d(dims)[0] == "time":
                    self.file[name][start:stop] = values
        self.written += self.count
        self.count = 0

    def lateral_history(self):
        self._flush()
        if self.file is None:
            return np.zeros(0), np.zeros((0, N_WHEELSETS))
        return self.file["time"][:].data, self.file["wheelset_lateral"][:].data

    def dataset(self, output_step, extra=None):
        """The run's dataset opened from the file (lazily), its attributes (:func:`attributes`) and
        ``extra`` ones written to it."""
        self._flush()
        file = self.file
        attrs = attributes(
            self.built,
            output_step,
            file["time"][:].data,
            file["wheelset_lateral"][:].data,
            lambda: file["wheel_radius_deviation"][:].data,
        )
        set_attributes(file, {**attrs, **(extra or {})})
        self.close()
        return xr.open_dataset(self.path, engine="netcdf4")

    def close(self):
        """Close the file (a failed run leaves it incomplete; the caller removes it)."""
        if self.file is not None:
            self.file.close()
            self.file = None
        super().close()


def set_attributes(target, attrs):
    """Write global attributes ``attrs`` to a NetCDF file (a path, or an open ``netCDF4.Dataset``),
    as xarray writes them: lists of strings as string arrays, other values as they are."""
    if not isinstance(target, netCDF4.Dataset):
        with netCDF4.Dataset(target, "a") as file:
            set_attributes(file, attrs)
        return
    for key, value in attrs.items():
        if isinstance(value, list | tuple) and all(isinstance(v, str) for v in value):
            target.setncattr_string(key, value)
        else:
            target.setncattr(key, value)


def sample(system, t, u, v, posed=None):
    """One output sample: per wheel the resultant of its contact patches (forces summed, contact
    geometry and creepages weighted by the patches' normal forces, :meth:`ContactState.resultant`),
    as the rows of ``wheels`` (:data:`WHEEL_QUANTITIES`, one compiled pass, :func:`_wheel_rows`),
    and with more than one patch per wheel the patches' own normal forces and contact positions.
    ``posed``: the poses and patches of the step's acceleration at the same positions
    (:meth:`CoupledSystem.posed_at`), kept."""
    posed = system.posed_state(t, u, v, posed)
    g = system.geometry
    P = system.n_patches
    wheels, patches = np.empty((len(WHEEL_QUANTITIES), N_WHEELS)), np.empty((2, N_WHEELS, P))
    _sample_rows(
        SIDE_SIGN, posed.disp, posed.rate, posed.contact, posed.rail, posed.dz_seen, system.speed, g.nominal_radius,
        g.head_height, system.contact.spin_moment, posed.z_irr, posed.deviation, _MEAN_ROWS, wheels, patches,
    )  # fmt: skip
    rec = dict(
        time=t,
        wheels=wheels,
        wheel_angle=system.wheel_angle(t, u),
        vehicle=u[system.vehicle_slice].copy(),
        yaw_damper_force=system.vehicle.maxwell_forces(v[system.maxwell_slice]),
    )
    if P > 1:
        rec["patch_normal_force"], rec["patch_wheel_contact_y"] = patches
    return rec


PATCH_RESULTANTS = (
    "wheel_contact_y",
    "rail_contact_y",
    "rolling_radius",
    "contact_angle",
    "creepage_longitudinal",
    "creepage_lateral",
    "creepage_spin",
)
"""Per-wheel output quantities that are normal-force-weighted means over the contact patches."""

_RECORD_MEANS = PATCH_RESULTANTS + ("a", "b")  # the contact fields of the patch means, semi-axes last
_CREEPAGES = ("creepage_longitudinal", "creepage_lateral", "creepage_spin")
# rows of the patch means among the contact model's fields followed by the three creepages
_MEAN_ROWS = np.array([(_FIELDS + _CREEPAGES).index(name) for name in _RECORD_MEANS])
_MEAN_ROWS.setflags(write=False)  # as in the compiled step, which reads it as a global (SIDE_SIGN)
_SEPARATION = _FIELDS.index("separation")

WHEEL_QUANTITIES = (
    "normal_force",
    "vertical_force",
    "lateral_force",
    "creep_force_longitudinal",
    "creep_force_lateral",
    "rail_vertical_displacement",
    "rail_lateral_displacement",
    "wheel_roll",
    "wheel_yaw",
    "irregularity",
    "wheel_radius_deviation",
    *PATCH_RESULTANTS,
    "contact_semi_axis_a",
    "contact_semi_axis_b",
)
"""The per-wheel quantities of a sample, the rows of its ``wheels`` (the patch means last, in the
order of ``_RECORD_MEANS``)."""


@numba.njit(cache=True)
def _wheel_rows(
    side, force, normal_force, creep_x, creep_y, rail_vertical, rail_lateral, rotation, irregularity, deviation,
    means, separation, out,
):  # fmt: skip
    """The rows of :data:`WHEEL_QUANTITIES` into ``out`` (quantities, wheels): the patch sums of
    the normal force, the vertical and lateral (``-side F_y``) force and the creep forces, the rail
    displacements (lateral ``-side y``), the wheel's roll and yaw, the irregularity and radius
    deviation, then the normal-force-weighted patch means of the fields ``means``
    (:func:`~dynamics.system._resultants`)."""
    n_wheels, n_patches = normal_force.shape
    for k in range(n_wheels):
        total, vertical, lateral, fx, fy = 0.0, 0.0, 0.0, 0.0, 0.0
        for j in range(n_patches):
            total += normal_force[k, j]
            vertical += force[k, j, 2]
            lateral += force[k, j, 1]
            fx += creep_x[k, j]
            fy += creep_y[k, j]
        out[0, k], out[1, k], out[2, k], out[3, k], out[4, k] = total, vertical, -side[k] * lateral, fx, fy
        out[5, k], out[6, k] = rail_vertical[k], -side[k] * rail_lateral[k]
        out[7, k], out[8, k], out[9, k], out[10, k] = rotation[k, 0], rotation[k, 2], irregularity[k], deviation[k]
    _resultants(means, normal_force, separation, out[11:])


@numba.njit(cache=True)
def _sample_rows(
    side, disp, rate, contact, rail, vertical_slope, speed, nominal_radius, head_height, spin_moment, irregularity,
    deviation, mean_rows, out, patches,
):  # fmt: skip
    """A sample's :data:`WHEEL_QUANTITIES` into ``out`` (quantities, wheels) from the poses and patches
    of a :data:`~dynamics.system.Posed`: the creepages and loads of every patch
    (:func:`~dynamics.system._patch_loads`, as :meth:`CoupledSystem.contact_state`), then
    :func:`_wheel_rows` with the patch means of the rows ``mean_rows`` of the contact fields followed
    by the creepages; into ``patches`` (2, wheels, patches) the patches' normal forces and their
    contact positions on the wheel (NaN where unloaded)."""
    n_wheels, n_patches, n_fields = side.size, contact.shape[2], contact.shape[0]
    fields = np.empty((n_fields + 3, n_wheels, n_patches))
    fields[:n_fields] = contact
    creep, lever_y = np.empty((3, n_wheels, n_patches)), np.empty((n_wheels, n_patches))
    loads = np.empty((3, n_wheels, n_patches, 3))  # arms, forces and moments
    arm, force, moment = loads[0], loads[1], loads[2]
    _patch_loads(
        side, disp, rate, contact, rail[3:], vertical_slope, speed, nominal_radius, head_height, spin_moment,
        fields[n_fields:], creep, arm, lever_y, force, moment,
    )  # fmt: skip
    normal = contact[_NORMAL]
    _wheel_rows(
        side, force, normal, creep[0], creep[1], rail[0], rail[1], disp[:, 3:], irregularity, deviation,
        fields[mean_rows], contact[_SEPARATION], out,
    )  # fmt: skip
    for k in range(n_wheels):
        for j in range(n_patches):
            patches[0, k, j] = normal[k, j]
            patches[1, k, j] = contact[_WHEEL_Y, k, j] if normal[k, j] > 0.0 else np.nan


def variables(built, records):
    """The dataset variables and coordinates of ``records`` (quantity: samples), each as (dims,
    values, attributes): SI units, long names."""
    system, veh = built.system, built.vehicle
    t = records["time"]
    coords = {
        "time": ("time", t, {"units": "s", "long_name": "time since the start of the run"}),
        "wheelset": ("wheelset", np.arange(1, N_WHEELSETS + 1), {"long_name": "wheelset number from the front"}),
        "side": ("side", ["left", "right"], {"long_name": "vehicle side, looking forward"}),
    }
    per_wheel = {
        "normal_force": ("N", "wheel/rail normal force"),
        "vertical_force": ("N", "vertical force of the wheel on the rail, positive downward"),
        "lateral_force": ("N", "lateral force of the wheel on the rail, positive towards the field side"),
        "wheel_contact_y": (
            "m",
            "lateral position of the contact point on the wheel from the nominal rolling circle, "
            "positive towards the field side",
        ),
        "rail_contact_y": (
            "m",
            "lateral position of the contact point on the rail from the rail profile origin, "
            "positive towards the field side",
        ),
        "rolling_radius": ("m", "wheel rolling radius at the contact point"),
        "contact_angle": ("rad", "contact angle, positive with the contact plane falling towards the track centre"),
        "creepage_longitudinal": ("1", "longitudinal creepage"),
        "creepage_lateral": ("1", "lateral creepage"),
        "creepage_spin": ("m-1", "spin creepage"),
        "creep_force_longitudinal": ("N", "longitudinal creep force on the wheel"),
        "creep_force_lateral": ("N", "lateral creep force on the wheel (contact plane)"),
        "rail_vertical_displacement": ("m", "vertical displacement of the rail under the wheel, positive downward"),
        "rail_lateral_displacement": (
            "m",
            "lateral displacement of the rail axis under the wheel, positive towards the field side",
        ),
        "wheel_roll": ("rad", "roll angle of the wheel (rigid motion plus deformation), vehicle frame"),
        "wheel_yaw": ("rad", "yaw angle of the wheel (rigid motion plus deformation)"),
        "irregularity": ("m", "vertical irregularity under the wheel, positive raising the rail head"),
        "wheel_radius_deviation": (
            "m",
            "radius deviation of the wheel at the contact (out-of-roundness), positive where the wheel is larger",
        ),
        "contact_semi_axis_a": ("m", "contact ellipse semi-axis in the rolling direction"),
        "contact_semi_axis_b": ("m", "contact ellipse semi-axis in the lateral direction"),
    }
    weighted = PATCH_RESULTANTS + ("contact_semi_axis_a", "contact_semi_axis_b")
    data = {}
    wheels = records["wheels"]
    for name, (units, long_name) in per_wheel.items():
        arr = wheels[:, WHEEL_QUANTITIES.index(name)].reshape(len(t), N_WHEELSETS, 2)
        if name in weighted and system.n_patches > 1:
            long_name += " (mean over the contact patches weighted by their normal forces)"
        data[name] = (("time", "wheelset", "side"), arr, {"units": units, "long_name": long_name})
    if system.n_patches > 1:
        coords["patch"] = (
            "patch",
            np.arange(1, system.n_patches + 1),
            {"long_name": "contact patch of the wheel, ordered from the flange towards the field side"},
        )
        for name, units, long_name in (
            ("patch_normal_force", "N", "normal force of the contact patch"),
            (
                "patch_wheel_contact_y",
                "m",
                "lateral position of the contact patch on the wheel from the nominal rolling circle, "
                "positive towards the field side (NaN: the patch carries no load)",
            ),
        ):
            arr = records[name].reshape(len(t), N_WHEELSETS, 2, system.n_patches)
            data[name] = (("time", "wheelset", "side", "patch"), arr, {"units": units, "long_name": long_name})
    data["wheel_angle"] = (
        ("time", "wheelset"),
        records["wheel_angle"],
        {
            "units": "rad",
            "long_name": "wheelset rotation angle phi, unwrapped, positive rolling forward (spin perturbation "
            "included); the wheel's material angle in contact is theta = phi mod 2 pi (wear.roughness)",
        },
    )
    q = records["vehicle"]
    units_of = {"lateral": "m", "vertical": "m", "roll": "rad", "pitch": "rad", "yaw": "rad", "spin": "rad"}
    for body in ("carbody", "frame_1", "frame_2"):
        for dof in ("lateral", "vertical", "roll", "pitch", "yaw"):
            data[f"{body}_{dof}"] = (
                ("time",),
                q[:, veh.dof(f"{body}.{dof}")],
                {"units": units_of[dof], "long_name": f"{body.replace('_', ' ')} {dof} displacement"},
            )
    for dof in ("lateral", "vertical", "roll", "yaw"):
        cols = [veh.dof(f"wheelset_{i}.{dof}") for i in range(1, N_WHEELSETS + 1)]
        data[f"wheelset_{dof}"] = (
            ("time", "wheelset"),
            q[:, cols],
            {"units": units_of[dof], "long_name": f"wheelset {dof} displacement (rigid-body DOF)"},
        )
    if veh.n_maxwell:
        coords["yaw_damper"] = ("yaw_damper", [e.name for e in veh.yaw_dampers], {"long_name": "yaw damper"})
        data["yaw_damper_force"] = (
            ("time", "yaw_damper"),
            records["yaw_damper_force"],
            {
                "units": "N",
                "long_name": "yaw damper force (Maxwell element), positive with the frame end ahead of the carbody end",
            },
        )
    if isinstance(veh.wheelsets[0], ElasticWheelset):
        ws = veh.wheelsets[0]
        modes = list(ws.dof_names[5:])
        cols = [[veh.dof(f"wheelset_{i}.{m}") for m in modes] for i in range(1, N_WHEELSETS + 1)]
        coords["elastic_mode"] = ("elastic_mode", modes, {"long_name": "elastic wheelset mode (FE label)"})
        data["modal_coordinate"] = (
            ("time", "wheelset", "elastic_mode"),
            q[:, np.array(cols)],
            {"units": "kg1/2 m", "long_name": "modal coordinate of the mass-normalised elastic mode"},
        )
        R = system.R
        roll_def = np.einsum("kn,tn->tk", R[:, 0, :] * modal_mask(veh), q).reshape(len(t), N_WHEELSETS, 2)
        yaw_def = np.einsum("kn,tn->tk", R[:, 2, :] * modal_mask(veh), q).reshape(len(t), N_WHEELSETS, 2)
        data["wheel_roll_deformation"] = (
            ("time", "wheelset", "side"),
            roll_def,
            {"units": "rad", "long_name": "roll of the wheel from the axle deformation"},
        )
        data["wheel_yaw_deformation"] = (
            ("time", "wheelset", "side"),
            yaw_def,
            {"units": "rad", "long_name": "yaw of the wheel from the axle deformation"},
        )
    return data, coords


def attributes(built, output_step, time, wheelset_lateral, radius_deviation):
    """The run's attributes: model, excitation, numerical settings, the out-of-roundness and the
    lateral growth detector (:func:`dynamics.stability.lateral_growth`) on the first wheelset's
    ``wheelset_lateral`` (time, wheelset); ``radius_deviation`` (time, wheelset, side), or a
    callable giving it, is read only for wheels without order amplitudes."""
    system, veh = built.system, built.vehicle
    exc = built.excitation
    attrs = dict(
        model=built.model,
        quasi_static=int(built.frozen.size > 0),
        wheel_kinematics=getattr(veh.wheelsets[0], "wheel_kinematics", "rigid"),
        modal_frequency_factor=built.modal_frequency_factor,
        excitation=exc["type"],
        speed=built.speed,
        speed_units="m s-1",
        time_step=built.time_step,
        output_step=output_step,
        lead_in=built.lead_in,
        track_length=built.track.length,
        track_sleepers=built.track.n_sleepers,
        track_modes_per_field=built.track.n_modes,
        static_wheel_load=float(np.mean(built.wheel_load)),
        gyroscopic=system.gyroscopic,
        contact_model=built.contact_model,
        creep_damping=built.creep_damping,
        implicit_stiffness_dofs=0 if built.stiffness_filter is None else int(np.sum(built.stiffness_filter < 1.0)),
        contact_patches_per_wheel=system.n_patches,
        yaw_dampers=veh.n_maxwell,
        traction_coefficient=system.traction_coefficient,
        initial_wheel_angle=system.initial_wheel_angle,
        initial_wheel_angle_units="rad",
        **_out_of_roundness_record(system, radius_deviation),
        out_of_roundness_max_amplitude_units="m",
    )
    for key, value in exc.items():
        if key != "type":
            attrs[f"excitation_{key}"] = value
    growth = lateral_growth(time, wheelset_lateral)
    attrs.update(
        lateral_growth_rate=growth.rate,
        lateral_growth_rate_units="s-1",
        lateral_growth_window=growth.window,
        lateral_growth_limit=GROWTH_RATE_LIMIT,
        lateral_growth_amplitude=growth.amplitude,
        lateral_growth_factor=growth.factor,
        lateral_growth_factor_limit=GROWTH_FACTOR,
        lateral_growth_round_off_amplitude=ROUND_OFF_AMPLITUDE,
        lateral_growth_round_off_factor_limit=ROUND_OFF_GROWTH_FACTOR,
        lateral_instability=growth.message([f"wheelset {i}" for i in range(1, N_WHEELSETS + 1)]),
    )
    attrs.update(built.wheelset_mass_record)  # wheelset_rigid_body: source, both values
    attrs["wheelset_mass_units"] = "kg; inertias kg m2; difference = vehicle - fe"
    return attrs


def _out_of_roundness_record(system, deviation):
    """Run attributes of the wheels' out-of-roundness: ``out_of_roundness`` ("none", "orders 1-N" or
    "deviation functions") and ``out_of_roundness_max_amplitude`` [m], the largest order amplitude
    (the largest recorded ``|Delta r|`` for objects without amplitudes)."""
    wheels = system.out_of_roundness
    if wheels is None:
        return {"out_of_roundness": "none", "out_of_roundness_max_amplitude": 0.0}
    if all(hasattr(w, "amplitudes") for w in wheels):
        orders = max(np.size(w.amplitudes) for w in wheels)
        amplitude = max(float(np.max(w.amplitudes, initial=0.0)) for w in wheels)
        return {"out_of_roundness": f"orders 1-{orders}", "out_of_roundness_max_amplitude": amplitude}
    deviation = deviation() if callable(deviation) else deviation
    return {"out_of_roundness": "deviation functions", "out_of_roundness_max_amplitude": float(np.abs(deviation).max())}


def modal_mask(vehicle):
    """1 at the vehicle DOFs that are elastic wheelset modal coordinates, 0 elsewhere (n_dof,)."""
    mask = np.zeros(vehicle.n_dof)
    for i, name in enumerate(vehicle.dof_names):
        if name.startswith("wheelset_") and name.split(".")[1] not in RigidWheelset.rigid_dof_names:
            mask[i] = 1.0
    return mask
