"""The element declarations (webline.kinds) and what is derived from them.

Before the redesign each kind was written by hand in many places: a pydantic table per
kind (files/schema.py), the kind maps of files/load.py, compile.py and elements.py, the
controllers each kind allows (compile.py), the dimensions sweeps fall back on
(sweep/spec.py) and the kernel's column numbers (kernel/layout.py). The literals below are
those hand-written copies as they stood at the last commit before they were derived
(main 37c4f0a); each test checks that the derivation says the same (names, dimensions,
required fields, defaults, codes, allowed controllers), so a declaration that drifts from
the behaviour the files and the kernel had is caught.
"""

from __future__ import annotations

import dataclasses
import math
import typing

import pytest

from webline import kinds
from webline.kinds.spec import REQUIRED

# -- the hand-written copies, as they were ------------------------------------------

#: files/schema.py: every element (and part) table's fields: (dimension or type, required).
OLD_TABLES = {'BandBrakeTable': {'cof': ('dimensionless', True),
                    'end': ('time', False),
                    'points': ('points:', False),
                    'rate': ('force rate', False),
                    'start': ('time', False),
                    'weight': ('force', False),
                    'wrap': ('angle', True)},
 'BearingTable': {'coulomb': ('torque', False),
                  'static': ('torque', False),
                  'stribeck_speed': ('angular speed', False),
                  'viscous': ('rotational damping', False)},
 'FrictionBrakeTable': {'end': ('time', False),
                        'points': ('points:', False),
                        'rate': ('torque rate', False),
                        'start': ('time', False),
                        'torque': ('torque', False)},
 'MotorTable': {'current_limit': ('current', False),
                'damping': ('rotational damping', False),
                'gear_ratio': ('dimensionless', False),
                'inertia': ('inertia', False),
                'torque_constant': ('torque constant', False)},
 'RollerTable': {'angle_in': ('angle', False),
                 'angle_out': ('angle', False),
                 'bearing': ('table:BearingTable', False),
                 'cof': ('dimensionless', False),
                 'cof_decay_speed': ('speed', False),
                 'friction_brake': ('table:FrictionBrakeTable', False),
                 'kind': ('text', True),
                 'kinetic_cof': ('dimensionless', False),
                 'name': ('text', True),
                 'position': ('position', False),
                 'radius': ('length', True),
                 'roughness': ('length', False),
                 'wrap': ('angle', False),
                 'wrap_side': ('wrap_side', False)},
 'WebTable': {'density': ('density', False),
              'modulus': ('modulus', True),
              'roughness': ('length', False),
              'thickness': ('length', True),
              'width': ('length', True)},
 'dancer': {'angle_in': ('angle', False),
            'angle_limit': ('angle', False),
            'angle_out': ('angle', False),
            'arm_in': ('length', False),
            'arm_inertia': ('inertia', True),
            'arm_length': ('length', False),
            'arm_out': ('length', False),
            'bearing': ('table:BearingTable', False),
            'cg_distance': ('length', False),
            'cof': ('dimensionless', False),
            'cof_decay_speed': ('speed', False),
            'friction_brake': ('table:FrictionBrakeTable', False),
            'inertia': ('inertia', True),
            'initial_angle': ('angle', False),
            'kind': ('kind', True),
            'kinetic_cof': ('dimensionless', False),
            'loading_tension': ('tension', False),
            'loading_torque': ('torque', False),
            'mass': ('mass', False),
            'name': ('text', True),
            'pivot': ('position', False),
            'pivot_damping': ('rotational damping', False),
            'position': ('position', False),
            'radius': ('length', True),
            'roughness': ('length', False),
            'spring': ('rotational stiffness', False),
            'wrap': ('angle', False),
            'wrap_side': ('wrap_side', False)},
 'driven': {'angle_in': ('angle', False),
            'angle_out': ('angle', False),
            'bearing': ('table:BearingTable', False),
            'cof': ('dimensionless', False),
            'cof_decay_speed': ('speed', False),
            'friction_brake': ('table:FrictionBrakeTable', False),
            'inertia': ('inertia', True),
            'kind': ('kind', True),
            'kinetic_cof': ('dimensionless', False),
            'motor': ('table:MotorTable', False),
            'name': ('text', True),
            'position': ('position', False),
            'radius': ('length', True),
            'roughness': ('length', False),
            'wrap': ('angle', False),
            'wrap_side': ('wrap_side', False)},
 'idler': {'angle_in': ('angle', False),
           'angle_out': ('angle', False),
           'band_brake': ('table:BandBrakeTable', False),
           'bearing': ('table:BearingTable', False),
           'cof': ('dimensionless', False),
           'cof_decay_speed': ('speed', False),
           'friction_brake': ('table:FrictionBrakeTable', False),
           'inertia': ('inertia', True),
           'kind': ('kind', True),
           'kinetic_cof': ('dimensionless', False),
           'name': ('text', True),
           'position': ('position', False),
           'radius': ('length', True),
           'roughness': ('length', False),
           'wrap': ('angle', False),
           'wrap_side': ('wrap_side', False)},
 'rewind': {'angle_in': ('angle', False),
            'angle_out': ('angle', False),
            'bearing': ('table:BearingTable', False),
            'cof': ('dimensionless', False),
            'cof_decay_speed': ('speed', False),
            'core_inertia': ('inertia', True),
            'core_radius': ('length', True),
            'friction_brake': ('table:FrictionBrakeTable', False),
            'kind': ('kind', True),
            'kinetic_cof': ('dimensionless', False),
            'motor': ('table:MotorTable', False),
            'name': ('text', True),
            'position': ('position', False),
            'radius': ('length', True),
            'roughness': ('length', False),
            'wrap': ('angle', False),
            'wrap_side': ('wrap_side', False)},
 'span': {'EA': ('force', False), 'kind': ('kind', True), 'length': ('length', False), 'name': ('text', True)},
 'unwind': {'angle_in': ('angle', False),
            'angle_out': ('angle', False),
            'bearing': ('table:BearingTable', False),
            'cof': ('dimensionless', False),
            'cof_decay_speed': ('speed', False),
            'core_inertia': ('inertia', True),
            'core_radius': ('length', True),
            'friction_brake': ('table:FrictionBrakeTable', False),
            'kind': ('kind', True),
            'kinetic_cof': ('dimensionless', False),
            'motor': ('table:MotorTable', False),
            'name': ('text', True),
            'position': ('position', False),
            'radius': ('length', True),
            'roughness': ('length', False),
            'wound_in_tension': ('tension', False),
            'wrap': ('angle', False),
            'wrap_side': ('wrap_side', False)}}
OLD_FILE_ONLY_FIELDS = ['kind', 'loading_tension', 'pivot', 'position', 'sources', 'type', 'wrap_side']

#: elements.py: each dataclass's fields and defaults ("REQUIRED": no default).
OLD_DEFAULTS = {'BandBrake': {'cof': 'REQUIRED',
               'end': math.inf,
               'points': None,
               'rate': 0.0,
               'start': 0.0,
               'weight': None,
               'wrap': 'REQUIRED'},
 'Bearing': {'coulomb': 0.0, 'static': None, 'stribeck_speed': None, 'viscous': 0.0},
 'Dancer': {'angle_in': 0.0,
            'angle_limit': 0.5235987755982988,
            'angle_out': 0.0,
            'arm_in': None,
            'arm_inertia': 'REQUIRED',
            'arm_length': 'REQUIRED',
            'arm_out': None,
            'bearing': 'factory:Bearing',
            'cg_distance': 0.0,
            'cof': None,
            'cof_decay_speed': None,
            'friction_brake': None,
            'inertia': 'REQUIRED',
            'initial_angle': 0.0,
            'kinetic_cof': None,
            'loading_torque': 'REQUIRED',
            'mass': 0.0,
            'name': 'REQUIRED',
            'pivot_damping': 0.0,
            'radius': 'REQUIRED',
            'roughness': None,
            'spring': 0.0,
            'wrap': None},
 'DrivenRoller': {'angle_in': 0.0,
                  'angle_out': 0.0,
                  'bearing': 'factory:Bearing',
                  'cof': None,
                  'cof_decay_speed': None,
                  'friction_brake': None,
                  'inertia': 'REQUIRED',
                  'kinetic_cof': None,
                  'motor': None,
                  'name': 'REQUIRED',
                  'radius': 'REQUIRED',
                  'roughness': None,
                  'wrap': None},
 'FrictionBrake': {'end': math.inf, 'points': None, 'rate': 0.0, 'start': 0.0, 'torque': None},
 'Idler': {'angle_in': 0.0,
           'angle_out': 0.0,
           'band_brake': None,
           'bearing': 'factory:Bearing',
           'cof': None,
           'cof_decay_speed': None,
           'friction_brake': None,
           'inertia': 'REQUIRED',
           'kinetic_cof': None,
           'name': 'REQUIRED',
           'radius': 'REQUIRED',
           'roughness': None,
           'wrap': None},
 'Motor': {'current_limit': math.inf, 'damping': 0.0, 'gear_ratio': 1.0, 'inertia': 0.0, 'torque_constant': None},
 'Rewind': {'angle_in': 0.0,
            'angle_out': 0.0,
            'bearing': 'factory:Bearing',
            'cof': None,
            'cof_decay_speed': None,
            'core_inertia': 'REQUIRED',
            'core_radius': 'REQUIRED',
            'friction_brake': None,
            'kinetic_cof': None,
            'motor': None,
            'name': 'REQUIRED',
            'radius': 'REQUIRED',
            'roughness': None,
            'wrap': None},
 'Span': {'EA': None, 'length': 'REQUIRED', 'name': 'REQUIRED'},
 'Unwind': {'angle_in': 0.0,
            'angle_out': 0.0,
            'bearing': 'factory:Bearing',
            'cof': None,
            'cof_decay_speed': None,
            'core_inertia': 'REQUIRED',
            'core_radius': 'REQUIRED',
            'friction_brake': None,
            'kinetic_cof': None,
            'motor': None,
            'name': 'REQUIRED',
            'radius': 'REQUIRED',
            'roughness': None,
            'wound_in_tension': None,
            'wrap': None},
 'Web': {'density': 1390.0, 'modulus': 'REQUIRED', 'roughness': None, 'thickness': 'REQUIRED', 'width': 'REQUIRED'}}

#: files/load.py _DATACLASSES and _KIND_NAMES; elements.py ROLLER_KINDS; compile.py _KIND_CODE.
OLD_DATACLASSES = {"unwind": "Unwind", "idler": "Idler", "dancer": "Dancer", "driven": "DrivenRoller",
                   "rewind": "Rewind", "span": "Span"}
OLD_KIND_NAMES = {"unwind": "an unwind roll", "idler": "an idler", "dancer": "a dancer", "driven": "a driven roller",
                  "rewind": "a rewind roll", "span": "a span"}
OLD_ROLLER_KINDS = ["unwind", "idler", "dancer", "driven", "rewind"]
OLD_KIND_CODE = {"Unwind": 0, "Idler": 1, "Dancer": 2, "DrivenRoller": 3, "Rewind": 4}

#: compile.py _controller_for: the controls each motorised kind allows, and what they need of a motor.
OLD_ALLOWED = {
    "unwind": ["DancerTrim", "TorqueControl", "SpeedLoop", "ShaftTorque", "ConstantCurrent"],
    "rewind": ["TorqueControl", "SpeedLoop", "ShaftTorque", "ConstantCurrent"],
    "driven": ["SpeedLoop", "IdealSpeed", "ShaftTorque", "ConstantCurrent"],
}
OLD_MOTOR_FIELDS_NEEDED = {"SpeedLoop": ("torque_constant",), "DancerTrim": ("torque_constant",),
                           "TorqueControl": ("torque_constant",), "ConstantCurrent": ("torque_constant",),
                           "ShaftTorque": (), "IdealSpeed": ()}
OLD_SLIP_CODES = {"none": 0, "whitworth": 1, "sfdr": 2, "stick_slip": 3, "dwivedula_pagilla": 4, "regularized": 5}

#: sweep/spec.py _FALLBACK_DIMENSIONS (by field name, whatever its owner).
OLD_FALLBACK_DIMENSIONS = {
    "weight": "force", "cof": "dimensionless", "kinetic_cof": "dimensionless", "wrap": "angle",
    "start": "time", "end": "time", "loading_torque": "torque",
    "cof_decay_speed": "speed", "torque": "torque", "rate": "torque rate",
}

#: kernel/layout.py: the codes, and the names of the roller columns (their numbers were
#: hand-assigned in order of addition; now they follow the declarations).
OLD_CODES = {"KIND_UNWIND": 0, "KIND_IDLER": 1, "KIND_DANCER": 2, "KIND_DRIVEN": 3, "KIND_REWIND": 4,
             "CTRL_NONE": 0, "CTRL_SPEED_PI": 1, "CTRL_IDEAL": 2, "CTRL_DANCER_TRIM": 3, "CTRL_TORQUE": 4,
             "CTRL_CURRENT": 5, "CTRL_SHAFT_TORQUE": 6, "SLIP_NONE": 0, "SLIP_WHITWORTH": 1, "SLIP_SFDR": 2,
             "SLIP_STICK_SLIP": 3, "SLIP_DWIVEDULA_PAGILLA": 4, "SLIP_REGULARIZED": 5}
OLD_COLUMNS = {
    "RI": """BAND_BRAKE CONTROL ENERGY FRICTION_BRAKE GAMMA GAMMA_RATE HAS_COULOMB KIND OMEGA RADIUS SFDR_TORQUE
             SLIDE SLIP_MODEL SPEED_INT TRIM_DANCER TRIM_INT VARIABLE_COF WEB_SPEED""",
    "RP": """AIR_FILM_COEF ANGLE_LIMIT ARM_IN ARM_INERTIA ARM_OUT BISECTOR_X BISECTOR_Y BRAKE_CAPSTAN BRAKE_END
             BRAKE_START BRAKE_WEIGHT CAPSTAN_KINETIC CAPSTAN_STATIC COF_DECAY_SPEED CORE_RADIUS COS_IN COS_OUT
             COULOMB CURRENT_LIMIT DP_B DP_P FEEDFORWARD GRAVITY HOLD_TENSION INERTIA INV_ARC_MASS INV_INERTIA
             INV_TORQUE_PER_AMP KI KP LOADING MU_KINETIC MU_STATIC PIVOT_DAMPING RADIUS RADIUS_RATE REG_SPEED
             ROUGHNESS SHAFT_TORQUE SIN_IN SIN_OUT SPEED_RATIO SPRING STATIC STRIBECK_SPEED TORQUE_PER_AMP TRIM_KI
             TRIM_KP TRIM_SETPOINT VISCOUS WOUND_COEF WRAP""",
    "RO": """BAND_WEIGHT BRAKE_METER BRAKE_TORQUE CAPACITY CAPSTAN_NOW_KINETIC CAPSTAN_NOW_STATIC COS_GAMMA CURRENT
             FILM FLUX FRICTION_FORCE LOAD_X LOAD_Y MARGIN MU_EFF NORMAL_FORCE RADIUS SIN_GAMMA SLIP_MODE
             SLIP_VELOCITY SPEED SPEED_REF STUCK TORQUE TRI_C TRI_D WEB_SPEED WEB_SPEED_OUT""",
}
#: Fields added to those tables since, each through its declaration (the tables above stay
#: the copies as they stood): table -> field -> (dimension, required).
ADDED_FIELDS = {
    "WebTable": {"retardation_time": ("time", False)},  # the Kelvin-Voigt web (issue 15, physics-notes 10)
}
#: Their defaults (dataclass -> field -> default), as ADDED_FIELDS.
ADDED_DEFAULTS = {"Web": {"retardation_time": 0.0}}
#: Added since through the declarations (issue 15, tension control: kinds/load_cell.py and
#: kinds/controllers.py); the checks below compare against the old copies plus these.
NEW_COLUMNS = {
    "RI": "CELL_FILTER DIAMETER TENSION_CELL TENSION_INT",
    "RP": "ANTI_WINDUP CELL_AXIS_X CELL_AXIS_Y CELL_INV_CALIBRATION CELL_INV_TAU DIAMETER_HOLD DIAMETER_INV_TAU "
          "FRICTION_COMP INERTIA_COMP TABLE_N TAPER TAPER_TENSION TENSION_KI TENSION_KP TENSION_SENSE "
          + " ".join(f"TABLE_X{k} TABLE_Y{k}" for k in range(8)),
    "RO": "",
}
NEW_CODES = {"CTRL_TENSION_TRIM": 7, "CTRL_WINDER_TENSION": 8}
NEW_ALLOWED = {"unwind": ["TensionTrim", "WinderTension"], "rewind": ["TensionTrim", "WinderTension"],
               "driven": ["TensionTrim"]}
#: The kinds that existed then (the load-cell idler was added through the new path).
OLD_KINDS = ("unwind", "idler", "dancer", "driven", "rewind", "span")


def _describe(table) -> dict:
    """A table's fields as (dimension or type, required), the form of OLD_TABLES."""
    from webline.files.schema import Dim

    out = {}
    for name, info in table.model_fields.items():
        if name == "sources":
            continue
        dims = [m.name for m in info.metadata if isinstance(m, Dim)]
        args = typing.get_args(info.annotation)
        sub = [a for a in args if isinstance(a, type) and hasattr(a, "model_fields")]
        if dims:
            kind = dims[0]
        elif sub:
            kind = "table:" + sub[0].__name__
        elif "list[" in str(info.annotation):
            inner = typing.get_args([a for a in args if typing.get_origin(a) is list][0])
            kind = "points:" + ",".join(m.name for a in inner for m in getattr(a, "__metadata__", ()) if isinstance(m, Dim))
        elif name in ("position", "pivot", "wrap_side"):
            kind = "wrap_side" if name == "wrap_side" else "position"
        elif "Literal" in str(info.annotation):
            kind = "kind"
        else:
            kind = "text"
        out[name] = (kind, info.is_required())
    return out


# -- the file tables ----------------------------------------------------------------

@pytest.mark.parametrize("name", sorted(OLD_TABLES))
def test_derived_file_tables_equal_the_hand_written_ones(name):
    """Each table has the same fields with the same dimensions and the same required
    fields as the table written by hand (the order of fields may differ)."""
    from webline.files import schema

    table = schema.ELEMENT_TABLES[name] if name in schema.ELEMENT_TABLES else getattr(schema, name)
    assert _describe(table) == {**OLD_TABLES[name], **ADDED_FIELDS.get(name, {})}


def test_file_only_fields_are_the_same():
    from webline.files.schema import FILE_ONLY_FIELDS

    assert sorted(FILE_ONLY_FIELDS) == OLD_FILE_ONLY_FIELDS


def test_the_element_tables_are_the_declared_kinds():
    from webline.files.schema import ELEMENT_TABLES

    assert tuple(ELEMENT_TABLES)[: len(OLD_KINDS)] == OLD_KINDS
    assert list(ELEMENT_TABLES) == [kind.name for kind in kinds.KINDS]


# -- the dataclasses ----------------------------------------------------------------

@pytest.mark.parametrize("name", sorted(OLD_DEFAULTS))
def test_declared_fields_keep_their_defaults(name):
    """The dataclasses moved into their kind modules keep every field and default."""
    import webline.elements as E

    cls = getattr(E, name)
    got = {}
    for f in kinds.fields_of(cls):
        if f.default is REQUIRED:
            got[f.name] = "REQUIRED"
        elif dataclasses.is_dataclass(f.default):
            got[f.name] = "factory:" + type(f.default).__name__
        else:
            got[f.name] = f.default
    assert got == {**OLD_DEFAULTS[name], **ADDED_DEFAULTS.get(name, {})}


def test_every_quantity_field_has_a_dimension_and_a_meaning():
    """A declared field is a quantity (with a dimension), a part, a profile or a text; and
    each has its one-line meaning (read from the class docstring or given)."""
    for kind in kinds.KINDS:
        for f in kind.fields:
            assert (f.dimension, f.part, f.points).count(None) >= 2, (kind.name, f.name)
            assert f.doc, (kind.name, f.name)


# -- the kind maps, controllers, slip models ------------------------------------------

def test_kind_maps_equal_the_hand_written_ones():
    from webline.compile import _KIND_CODE
    from webline.elements import ROLLER_KINDS
    from webline.files.load import _DATACLASSES, _KIND_NAMES

    assert {k: v.__name__ for k, v in _DATACLASSES.items() if k in OLD_KINDS} == OLD_DATACLASSES
    assert {k: v for k, v in _KIND_NAMES.items() if k in OLD_KINDS} == OLD_KIND_NAMES
    assert [k for k in ROLLER_KINDS if k in OLD_KINDS] == OLD_ROLLER_KINDS
    assert {cls.__name__: code for cls, code in _KIND_CODE.items() if cls.kind in OLD_KINDS} == OLD_KIND_CODE


def test_allowed_controllers_equal_the_hand_written_ones():
    import webline.control as control

    for name, kind in kinds.ROLLER_KINDS.items():
        allowed = [kinds.CONTROLLERS[c].class_name for c in kind.controllers]
        if name in OLD_KINDS:  # kinds added since (the nip, the linear dancer) have no hand-written copy
            assert allowed == OLD_ALLOWED.get(name, []) + NEW_ALLOWED.get(name, []), name
        for class_name in allowed:
            assert class_name == "" or hasattr(control, class_name)  # "": "none", undriven
    for class_name, needed in OLD_MOTOR_FIELDS_NEEDED.items():
        instance = object.__new__(getattr(control, class_name))
        assert kinds.controller_of(instance).motor_fields == needed


def test_slip_model_codes_and_names():
    from webline.scenario import SLIP_MODELS

    assert {name: m.code for name, m in kinds.SLIP_MODELS.items()} == OLD_SLIP_CODES
    assert tuple(kinds.SLIP_MODELS) == SLIP_MODELS


def test_declared_dimensions_cover_the_sweep_fallbacks():
    """Every dimension sweeps looked up by field name is the declared one of a field of
    that name. The name alone was ambiguous for ``rate``: a friction brake's is a torque
    rate, a band brake's a force rate; the declaration tells them apart."""
    owners = [kinds.Web, kinds.Bearing, kinds.Motor, kinds.FrictionBrake, kinds.BandBrake,
              *(kind.element for kind in kinds.KINDS)]
    for name, dimension in OLD_FALLBACK_DIMENSIONS.items():
        declared = {kinds.field_dimension(cls, (name,)) for cls in owners} - {None}
        assert dimension in declared, name
    assert kinds.field_dimension(kinds.Idler, ("friction_brake", "rate")) == "torque rate"
    assert kinds.field_dimension(kinds.Idler, ("band_brake", "rate")) == "force rate"


# -- the kernel layout ----------------------------------------------------------------

#: Columns and codes declared since (issue 15), beside the hand-written ones above: the
#: linear dancer (kinds/linear_dancer.py) and the dancer trim's watched position.
ADDED_COLUMNS = {
    "RI": "CARRIAGE CARRIAGE_RATE TRIM_POSITION NIP_PROFILE",
    "RP": """GUIDE_IN GUIDE_OUT CARRIAGE_MASS CARRIAGE_DAMPING CARRIAGE_SPRING ACTUATOR_FORCE CARRIAGE_GRAVITY
             TRAVEL_MIN TRAVEL_MAX NIP_GRIP_STATIC NIP_GRIP_KINETIC NIP_COF_STATIC NIP_COF_KINETIC""",
    "RO": "ACTUATOR NIP_FORCE NIP_FORCE_RATE",
}
ADDED_CODES = {"KIND_LINEAR_DANCER": 5, "KIND_NIP": 7}


def test_the_derived_layout_has_the_hand_written_columns_and_codes():
    """Same column names per array (and those added since), numbered 0..N-1 without gaps,
    and the same codes."""
    from webline.kernel import layout as K

    numbers = kinds.columns()
    for array, names in OLD_COLUMNS.items():
        expected = {f"{array}_{n}" for n in (names + " " + ADDED_COLUMNS.get(array, "") + " " + NEW_COLUMNS[array]).split()}
        got = {n for n in numbers if n.startswith(f"{array}_")}
        assert got == expected, array
        assert sorted(numbers[n] for n in got) == list(range(len(expected)))
        assert numbers[f"N_{array}"] == getattr(K, f"N_{array}") == len(expected)
        for name in expected:
            assert getattr(K, name) == numbers[name] and type(getattr(K, name)) is int
    assert kinds.codes() == {**OLD_CODES, **ADDED_CODES, **NEW_CODES}
    assert {name: getattr(K, name) for name in OLD_CODES} == OLD_CODES


def test_every_declared_kernel_column_is_read_or_written_by_the_package():
    """No declaration names a column nothing uses (a typo would make a dead column)."""
    from pathlib import Path

    import webline

    package = Path(webline.__file__).parent
    text = "\n".join(p.read_text() for p in package.rglob("*.py")
                     if p.relative_to(package).parts[0] != "kinds" and p.name != "layout.py")
    for name in kinds.columns():
        if not name.startswith("N_"):
            assert name in text, name


def test_a_changed_layout_changes_the_hash():
    """The cache key follows the layout: one more column, a renumbered one, or another
    generator version each give another hash; the same layout gives the same one."""
    numbers = kinds.layout()
    same = kinds.layout_hash(dict(numbers))
    assert kinds.layout_hash(numbers) == same
    assert kinds.layout_hash({**numbers, "RP_NEW": numbers["N_RP"], "N_RP": numbers["N_RP"] + 1}) != same
    swapped = {**numbers, "RP_KP": numbers["RP_KI"], "RP_KI": numbers["RP_KP"]}
    assert kinds.layout_hash(swapped) != same
    assert kinds.layout_hash(numbers, generator_version=99) != same


def test_a_changed_layout_gives_another_cache_folder(monkeypatch):
    """webline's kernels are cached in a folder named by the layout hash: the folder the
    kernels use now is the current hash's, and another layout's hash names another."""
    from webline import cache
    from webline.kernel import friction

    path = friction.band_brake_drag._cache._impl.locator.get_cache_path()
    assert path.endswith(f"-layout-{cache.kernel_layout_hash()}")
    base = path.removesuffix(f"-layout-{cache.kernel_layout_hash()}")
    other = kinds.layout_hash({**kinds.layout(), "RP_NEW": 52, "N_RP": 53})
    assert cache.layout_cache_path(base, other) != path
    assert cache.layout_cache_path(base) == path


def test_an_edited_equation_module_gives_another_cache_folder(tmp_path, monkeypatch):
    """numba checks a cached function against its own file only, so a caller's cached code
    would keep an old inlined equation: the cache folder's hash covers every kernel module's
    text (an edit to kernel/equations/span.py names another folder; the same text the same)."""
    import shutil

    from webline.kernel import cache_key

    shutil.copytree(cache_key._PACKAGE / "kernel", tmp_path / "kernel")
    monkeypatch.setattr(cache_key, "_PACKAGE", tmp_path)
    try:
        cache_key.kernel_layout_hash.cache_clear()
        before = cache_key.kernel_layout_hash()
        cache_key.kernel_layout_hash.cache_clear()
        assert cache_key.kernel_layout_hash() == before
        equation = tmp_path / "kernel" / "equations" / "span.py"
        equation.write_text(equation.read_text(encoding="utf-8") + "\n# an edit\n", encoding="utf-8")
        cache_key.kernel_layout_hash.cache_clear()
        assert cache_key.kernel_layout_hash() != before
    finally:
        cache_key.kernel_layout_hash.cache_clear()


def test_kernel_modules_see_the_derived_constants():
    """The kernel imports the constants by name; they are the derived numbers."""
    from webline.kernel import rhs

    for name in ("RP_RADIUS", "RI_OMEGA", "KIND_DANCER", "CTRL_SPEED_PI"):
        if hasattr(rhs, name):
            assert getattr(rhs, name) == kinds.layout()[name]


def test_the_kinds_package_imports_no_upper_layer():
    """webline.kinds is the bottom layer: only the standard library, numpy and
    webline.errors (so the kernel may import it)."""
    import ast
    from pathlib import Path

    for path in Path(kinds.__file__).parent.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level >= 2:
                assert node.module == "errors", (path.name, node.module)
            if isinstance(node, ast.ImportFrom) and node.level == 0:
                assert node.module.split(".")[0] in ("__future__", "dataclasses", "typing", "numpy"), path.name
