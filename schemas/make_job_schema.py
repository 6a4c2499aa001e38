#!/usr/bin/env python3
"""Writes schemas/job.schema.json (JSON Schema 2020-12) for guideway job files.

The parameter table below mirrors the engine's catalogue (engine/src/input/params.cpp); the unit
spellings mirror engine/src/base/units.cpp. tests/unit/test_params.cpp checks that every catalogue key
is in the schema, and tests/python/test_schema.py that this script reproduces the committed file.

    /usr/bin/python3 schemas/make_job_schema.py > schemas/job.schema.json
"""
import json
import re
import sys

UNITS = {
    "Length": ["m", "mm", "cm", "km", "ft", "in", "mi"],
    "Speed": ["m/s", "km/h", "kph", "mph", "ft/s"],
    "Force": ["N", "kN", "MN", "lb", "lbf", "lbs", "kip"],
    "Frequency": ["Hz"],
    "Pressure": ["Pa", "kPa", "MPa", "GPa", "N/m^2", "N/mm^2", "psi", "ksi"],
    "Density": ["kg/m^3", "g/cm^3", "lb/ft^3", "lbf/ft^3", "pcf", "kN/m^3", "N/m^3"],
    "FlexuralRigidity": ["N*m^2", "kN*m^2", "MN*m^2", "lb*in^2", "lbf*in^2", "kip*in^2",
                         "lb*ft^2", "lbf*ft^2"],
    "MassPerLength": ["kg/m", "slug/ft", "lb/ft", "lbm/ft"],
    "Acceleration": ["m/s^2", "g", "ft/s^2"],
    "SecondMoment": ["m^4", "cm^4", "mm^4", "in^4", "ft^4"],
    "Area": ["m^2", "cm^2", "mm^2", "in^2", "ft^2"],
}
SI = {"Length": "m", "Speed": "m/s", "Force": "N", "Frequency": "Hz", "Pressure": "Pa",
      "Density": "kg/m^3", "FlexuralRigidity": "N m^2", "MassPerLength": "kg/m",
      "Acceleration": "m/s^2", "SecondMoment": "m^4", "Area": "m^2"}
EXAMPLE = {"Length": "100 ft", "Speed": "150 mph", "Force": "80000 lb", "Frequency": "2 Hz",
           "Pressure": "5e6 psi", "Density": "150 lb/ft^3", "FlexuralRigidity": "9.66e12 lb*in^2",
           "MassPerLength": "2.5 slug/ft", "Acceleration": "0.04 g", "SecondMoment": "1e6 in^4",
           "Area": "2630 in^2"}

R, D, B = "response", "design", "both"
INF = None
# name, quantity, studies, description, min, min_inclusive, max, max_inclusive, choices
PARAMS = [
    ("k", "Integer", B, "spans per continuous unit (1 = single span); default 1", 1, True, 20, True, None),
    ("modes", "Integer", B, "beam modes per unit; default k (one band)", 1, True, INF, True, None),
    ("Vc", "Dimensionless", R, "crossing frequency ratio v / (l_s f*)", 0, False, INF, True, None),
    ("La", "Dimensionless", R, "suspension separation ratio l_a / l_s; default 0", 0, True, INF, True, None),
    ("Lp", "Dimensionless", R, "pad length ratio l_p / l_s; default 0", 0, True, INF, True, None),
    ("xi_m", "Dimensionless", B, "span modal damping ratio, every mode; default 0", 0, True, 1, False, None),
    ("Omega", "Dimensionless", R, "span to vehicle frequency ratio f* / f_v (optional)", 0, False, INF, True, None),
    ("M", "Dimensionless", R, "vehicle to span mass ratio (m_v + m_u) / (rho a l_s) (optional)", 0, True, INF, True, None),
    ("K", "Dimensionless", B, "primary to secondary stiffness ratio k_sr / k_b; default 10", 0, False, INF, True, None),
    ("Mu", "Dimensionless", B, "unsprung to sprung mass ratio m_u / m_v; default 0", 0, True, INF, True, None),
    ("Iv", "Dimensionless", B, "pitch inertia ratio I_v / (m_v l_a^2 / 12); default 1", 0, False, INF, True, None),
    ("xi_v", "Dimensionless", B, "vehicle suspension damping ratio; default 0.25", 0, True, INF, True, None),
    ("camber", "Dimensionless", B, "cosine camber amplitude at mid-span, units of y*; default 0", INF, True, INF, True, None),
    ("harmonics", "Integer", B, "Fourier terms of the suspension deflections; default 2k", 1, True, 500, True, None),
    ("speed", "Speed", B, "vehicle speed v", 0, False, INF, True, None),
    ("span_length", "Length", B, "span length l_s", 0, False, INF, True, None),
    ("weight", "Force", B, "vehicle weight W = (m_v + m_u) g", 0, False, INF, True, None),
    ("pad_length", "Length", B, "pad length l_p (design default 0)", 0, True, INF, True, None),
    ("attachment_length", "Length", B, "distance l_a between front and rear suspension (design default 0)", 0, True, INF, True, None),
    ("fv", "Frequency", B, "vehicle heave natural frequency f_v", 0, False, INF, True, None),
    ("EI", "FlexuralRigidity", R, "span flexural rigidity (with mass_per_length)", 0, False, INF, True, None),
    ("mass_per_length", "MassPerLength", R, "span mass per length rho a (with EI)", 0, False, INF, True, None),
    ("height", "Length", R, "span section height; EI and mass_per_length follow from section, E and density", 0, False, INF, True, None),
    ("section", "Section", B, "section family (default twin_i_beam): a name, {table: [[height, I, area], ...]} or {family: NAME, <dimension>: <length>, ...}", None, True, None, True, ["twin_i_beam", "box", "single_i"]),
    ("E", "Pressure", B, "elastic modulus of the span material; default 5e6 psi", 0, False, INF, True, None),
    ("density", "Density", B, "mass density, or weight density by its unit (kN/m^3), of the span material; default 150 lb/ft^3", 0, False, INF, True, None),
    ("comfort", "Comfort", D, "ride comfort specification (default dot-tlv-1975): a name or {table: [[frequency, rms acceleration], ...]}", None, True, None, True, ["dot-tlv-1975", "iso2631-1974-reduced-comfort"]),
    ("comfort_scale", "Dimensionless", D, "multiplies the permissible rms levels; default 1", 0, False, INF, True, None),
    ("camber_min", "Dimensionless", D, "lowest camber (units of y*) the design must tolerate (with camber_max)", INF, True, INF, True, None),
    ("camber_max", "Dimensionless", D, "highest camber (units of y*) the design must tolerate (with camber_min)", INF, True, INF, True, None),
    ("check_speeds", "Speeds", D, "lower speeds at which the design is also checked: a list, {from, to, step} or {linspace: [a, b, n]}", None, True, None, True, None),
    ("peak_limit", "Acceleration", D, "limit on the peak body acceleration (optional)", 0, False, INF, True, None),
    ("stress_from", "Text", D, "moment behind the design stress: moment (governing |M| anywhere on the unit, default), midspan_moment (mid-span, during the passage) or deflection (the report's pi^2 E c y_m / l_s^2)", None, True, None, True, ["moment", "midspan_moment", "deflection"]),
    ("vc_min", "Dimensionless", D, "lower end of the Vc bracket of the design iteration; default 0.05", 0, False, INF, True, None),
    ("vc_max", "Dimensionless", D, "upper end of the Vc bracket of the design iteration; default 4", 0, False, INF, True, None),
    ("steps_per_span", "Integer", B, "time steps per span crossing; default 256", 16, True, 65536, True, None),
    ("frame", "Text", R, "frame of the Fourier series: common (Appendix F) or rear; default common", None, True, None, True, ["common", "rear"]),
    ("force_threshold", "Dimensionless", B, "force variation above which the partially coupled model is flagged; default 0.15", 0, False, INF, True, None),
    ("max_crossings", "Integer", B, "span crossings allowed to reach the periodic steady state; default 60", 2, True, 10000, True, None),
    ("steady_tol", "Dimensionless", B, "relative tolerance of the steady state; default 1e-4", 0, False, INF, True, None),
    ("stations", "Integer", R, "stations per span for the envelopes along the unit, supports included; default 20", 1, True, 1000, True, None),
    ("headway", "Length", R, "distance between successive vehicles (front to front): the free vibration counts until the next arrives; default: until it has decayed", 0, False, INF, True, None),
]

RESPONSE_OUTPUTS = ["Ym", "Mtm", "Ym_span", "af", "bf", "ar", "br", "rms_front", "rms_rear",
                    "freq_ratio", "peak_accel_front", "peak_accel_rear", "force_variation",
                    "peak_accel_front_g", "peak_accel_rear_g", "Yof_max", "Yor_max",
                    "Ym_passage", "Mtm_passage", "x_station", "deflection_envelope_max",
                    "deflection_envelope_min", "moment_envelope_max", "moment_envelope_min",
                    "M_sag_max", "x_sag_max", "M_hog_max", "x_hog_max", "reaction_max",
                    "reaction_factor", "deflection_max", "deflection_midspan"]
DESIGN_OUTPUTS = ["EI", "I", "area", "height", "f1", "Vc", "ym", "deflection_ratio", "stress",
                  "concrete_per_length", "limiting_frequency", "limiting_harmonic",
                  "comfort_ratio", "iterations", "converged"]

NUM = r"(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?"


def unit_regex(symbol):
    """A unit symbol as the engine reads it: '^' optional, '*' also ' ', '-' or '·'."""
    out = ""
    for ch in symbol:
        if ch == "*":
            out += "[*· -]?"
        elif ch == "^":
            out += r"\^?"
        else:
            out += re.escape(ch)
    return out


def number_pattern(signed):
    return "[-+]?" + NUM if signed else r"\+?" + NUM


def scalar_schema(quantity, lo, lo_incl, hi, hi_incl):
    signed = lo is None or lo < 0
    num = {"type": "integer" if quantity == "Integer" else "number"}
    if lo is not None:
        num["minimum" if lo_incl else "exclusiveMinimum"] = lo
    if hi is not None:
        num["maximum" if hi_incl else "exclusiveMaximum"] = hi
    if quantity in ("Integer", "Dimensionless"):
        digits = r"[0-9]+" if quantity == "Integer" else NUM
        text = {"type": "string", "pattern": r"^\s*" + ("[-+]?" if signed else r"\+?") + digits + r"\s*$"}
        return {"oneOf": [num, text]}
    units = "|".join(unit_regex(u) for u in UNITS[quantity])
    text = {"type": "string",
            "pattern": r"^\s*" + number_pattern(signed) + r"\s*(?:" + units + r")?\s*$"}
    return {"oneOf": [num, text]}


def sweep_schema(scalar_ref, quantity):
    forms = [{"$ref": scalar_ref},
             {"type": "array", "minItems": 1, "items": {"$ref": scalar_ref},
              "description": "one case per element"}]
    if quantity not in ("Text",):
        forms.append({"$ref": "#/$defs/range"})
        forms.append({"$ref": "#/$defs/linspace"})
    return {"oneOf": forms}


def build():
    defs = {
        "range": {
            "type": "object", "description": "inclusive range {from, to, step} (to is kept when within 1e-9 step)",
            "required": ["from", "to", "step"], "additionalProperties": False,
            "properties": {"from": {"type": ["number", "string"]}, "to": {"type": ["number", "string"]},
                           "step": {"type": ["number", "string"]}}},
        "linspace": {
            "type": "object", "description": "{linspace: [a, b, n]}: n evenly spaced values from a to b",
            "required": ["linspace"], "additionalProperties": False,
            "properties": {"linspace": {"type": "array", "minItems": 3, "maxItems": 3,
                                        "prefixItems": [{"type": ["number", "string"]},
                                                        {"type": ["number", "string"]},
                                                        {"oneOf": [{"type": "integer", "minimum": 1},
                                                                   {"type": "string", "pattern": r"^\s*[0-9]+\s*$"}]}]}}},
    }
    for q in UNITS:
        defs["positive" + q] = scalar_schema(q, 0, False, None, True)
    defs["speedList"] = {"oneOf": [{"$ref": "#/$defs/positiveSpeed"},
                                   {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/positiveSpeed"}},
                                   {"$ref": "#/$defs/range"}, {"$ref": "#/$defs/linspace"}]}

    def table(columns, description):
        return {"type": "object", "required": ["table"], "additionalProperties": False,
                "description": description,
                "properties": {"table": {"type": "array", "minItems": 2,
                                         "items": {"type": "array", "minItems": len(columns),
                                                   "maxItems": len(columns),
                                                   "prefixItems": [{"$ref": "#/$defs/positive" + c} for c in columns]}}}}

    fixed_props, sweep_props = {}, {}
    for name, q, studies, desc, lo, lo_incl, hi, hi_incl, choices in PARAMS:
        studies_txt = {"both": "response and design studies", "response": "response studies only",
                       "design": "design studies only"}[studies]
        unit_txt = ""
        if q in SI:
            unit_txt = f" [{SI[q]}; units accepted: {', '.join(UNITS[q])}; e.g. \"{EXAMPLE[q]}\"]"
        full = f"{desc}{unit_txt} ({studies_txt})"
        if q == "Section":
            value = {"oneOf": [{"enum": choices},
                               table(["Length", "SecondMoment", "Area"], "section table: rows [height, I, area], increasing height"),
                               {"type": "object", "required": ["family"], "description": "a family with its dimensions (lengths)",
                                "properties": {"family": {"enum": choices}},
                                "additionalProperties": scalar_schema("Length", 0, True, None, True)}]}
        elif q == "Comfort":
            value = {"oneOf": [{"enum": choices},
                               table(["Frequency", "Acceleration"], "comfort table: rows [frequency, permissible rms acceleration], increasing frequency")]}
        elif q == "Speeds":
            value = {"$ref": "#/$defs/speedList"}
        elif q == "Text":
            value = {"enum": choices}
        else:
            value = scalar_schema(q, lo, lo_incl, hi, hi_incl)
        defs["value_" + name] = value
        ref = "#/$defs/value_" + name
        fixed_props[name] = {"description": full, "$ref": ref}
        if q in ("Section", "Comfort", "Speeds"):
            sweep_props[name] = {"description": full + "; swept as a list of whole values",
                                 "anyOf": [{"$ref": ref}, {"type": "array", "minItems": 1, "items": {"$ref": ref}}]}
        else:
            sweep_props[name] = dict(description=full, **sweep_schema(ref, q))
    defs["parameters"] = {"type": "object", "additionalProperties": False, "properties": fixed_props}
    defs["sweptParameters"] = {"type": "object", "minProperties": 1, "additionalProperties": False,
                               "properties": sweep_props}
    block = {"type": "object", "minProperties": 1, "maxProperties": 1, "additionalProperties": False,
             "description": "one sweep block: grid, zip or list",
             "properties": {
                 "grid": {"$ref": "#/$defs/sweptParameters",
                          "description": "cartesian product of its keys, one dimension per key"},
                 "zip": {"$ref": "#/$defs/sweptParameters",
                         "description": "equal-length lists advanced together: one dimension zip<N>"},
                 "list": {"type": "array", "minItems": 1,
                          "description": "explicit cases, each a mapping with the same keys: one dimension list<N>",
                          "items": {"allOf": [{"$ref": "#/$defs/parameters"}, {"minProperties": 1}]}}}}
    outputs = lambda names: {"oneOf": [{"enum": names}, {"type": "array", "minItems": 1, "uniqueItems": True,
                                                         "items": {"enum": names}}]}
    response_only = [p[0] for p in PARAMS if p[2] == R]
    design_only = [p[0] for p in PARAMS if p[2] == D]

    def study_keys_forbidden(keys):
        not_keys = {"not": {"anyOf": [{"required": [k]} for k in keys]}}
        return {"properties": {
            "fixed": not_keys,
            "sweep": {"items": {"properties": {"grid": not_keys, "zip": not_keys,
                                               "list": {"items": not_keys}}}}}}

    schema = {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "https://guideway.invalid/schemas/job.schema.json",
        "title": "guideway job file (format 1)",
        "description": "A parameter study for the guideway engine: fixed parameters and sweep blocks "
                       "(see docs/job-files.md). Dimensional values are numbers in SI or strings with units.",
        "type": "object",
        "required": ["guideway", "name"],
        "additionalProperties": False,
        "properties": {
            "guideway": {"const": 1, "description": "format version, required: 1"},
            "name": {"type": "string", "pattern": r"^[A-Za-z0-9_.-]+$",
                     "description": "names the default output results/<name>.h5 (letters, digits, _ . -)"},
            "description": {"type": "string", "pattern": r"^[^\n]*$", "description": "one line shown by plan"},
            "study": {"enum": ["response", "design"], "default": "response",
                      "description": "response: simulate a vehicle over a guideway; design: size spans to a comfort specification"},
            "solver": {"enum": ["partial", "coupled", "auto"], "default": "partial",
                       "description": "partial: constant-force model (seed 3.2); coupled: fully coupled (seed ch. 2); auto: coupled where the force variation is large"},
            "fixed": {"$ref": "#/$defs/parameters", "description": "parameters held constant (one value each)"},
            "sweep": {"type": "array", "minItems": 1, "items": block,
                      "description": "blocks combined as a cartesian product, first block slowest"},
            "outputs": {"description": "outputs to keep (default all of the study); 'histories' adds time histories"},
        },
        "allOf": [
            {"if": {"properties": {"study": {"const": "design"}}, "required": ["study"]},
             "then": {"properties": dict(study_keys_forbidden(response_only)["properties"],
                                         outputs=outputs(DESIGN_OUTPUTS + ["histories"]))},
             "else": {"properties": dict(study_keys_forbidden(design_only)["properties"],
                                         outputs=outputs(RESPONSE_OUTPUTS + ["histories"]))}},
        ],
        "$defs": defs,
    }
    return schema


if __name__ == "__main__":
    json.dump(build(), sys.stdout, indent=2, ensure_ascii=False)
    sys.stdout.write("\n")
