"""An H5MD 1.1 conformance checker (h5py), written against the specification's
text (H5MD 1.1.0 and its units module 1.0). check(path) returns the violated
rules as (rule, where, what) triples; RULES lists every rule it checks."""
import re

import h5py
import numpy as np

RULES = {
    "root": "the file has an /h5md group; particles, observables, connectivity and parameters, if present, are groups",
    "version": "/h5md has attribute version, Integer[2], major version 1 and minor version 1",
    "author": "/h5md/author is a group with a non-empty scalar fixed-length string attribute name; "
              "email, if present, is a scalar string of the form name@domain.tld",
    "creator": "/h5md/creator is a group with scalar fixed-length string attributes name and version",
    "modules": "every group in /h5md/modules has attribute version, Integer[2]",
    "units-module": "h5md/modules/units has a scalar string attribute system",
    "particles-box": "every group in /particles has a box group",
    "box-dimension": "box has attribute dimension, a scalar Integer D (2 or 3)",
    "box-boundary": "box has attribute boundary, fixed-length String[D], each 'periodic' or 'none'",
    "box-edges": "box/edges is a Float/Integer dataset [D] or [D][D] (or an element of such values); "
                 "it may be omitted only if every boundary is 'none'",
    "element": "every object under /particles/<group> (except box) and /observables is an H5MD element: "
               "a dataset, or a group holding step, value and optionally time and nothing else",
    "step": "an element's step is an Integer dataset, either [variable] and strictly increasing, "
            "or scalar (fixed interval) with an optional Integer offset attribute",
    "time": "an element's time, if present, is a Float or Integer dataset shaped like step, increasing",
    "value": "an element's value has rank >= 1 and, with explicit steps, as many rows as step",
    "particle-shape": "per-particle elements (position, image, velocity, force, mass, species, id, charge) "
                      "hold one row per particle, all with the same particle count N; vectors have D components",
    "position-type": "position, velocity, force and image values are Float or Integer; species Integer or Enumeration",
    "image": "image is present only together with position, and its step and time are hard links to position's",
    "observables-groups": "a group under /observables that is not an element holds observables of a particle "
                          "subset: it is named like a group in /particles and holds only elements",
    "unit-attribute": "a unit attribute is a scalar ASCII string attached to an element's time or value "
                      "dataset or to a time-independent element dataset (never to step)",
    "unit-string": "a unit string is unit factors separated by single spaces: at most one number, first; "
                   "symbols at most once each, optionally followed by a non-zero signed integer power",
    "units-need-module": "unit attributes appear only when h5md/modules/units is present",
}

STANDARD_ROOT = ("particles", "observables", "connectivity", "parameters")
PER_PARTICLE = ("position", "image", "velocity", "force", "mass", "species", "id", "charge")
VECTOR = ("position", "image", "velocity", "force")


def _is_string(a):
    return isinstance(a, (bytes, str, np.bytes_, np.str_))


def _fixed_string_attr(obj, name):
    """(ok, value): a scalar fixed-length string attribute."""
    if name not in obj.attrs:
        return False, None
    aid = obj.attrs.get_id(name)
    t = aid.get_type()
    if not isinstance(t, h5py.h5t.TypeStringID) or t.is_variable_str() or aid.shape != ():
        return False, obj.attrs[name]
    v = obj.attrs[name]
    return True, v.decode() if isinstance(v, bytes) else str(v)


def _scalar_string_attr(obj, name):
    if name not in obj.attrs:
        return False, None
    aid = obj.attrs.get_id(name)
    if not isinstance(aid.get_type(), h5py.h5t.TypeStringID) or aid.shape != ():
        return False, None
    v = obj.attrs[name]
    return True, v.decode() if isinstance(v, bytes) else str(v)


def _int2(obj, name):
    if name not in obj.attrs:
        return None
    v = np.asarray(obj.attrs[name])
    if v.shape != (2,) or v.dtype.kind not in "iu":
        return None
    return [int(x) for x in v]


_NUMBER = re.compile(r"^[0-9]+(\.[0-9]+)?([+-][0-9]+)?$")
_SYMBOL = re.compile(r"^([A-Za-z_][A-Za-z_]*)([+-][1-9][0-9]*)?$")


def unit_string_ok(s):
    if not s or s != s.strip() or "  " in s:
        return False
    seen = set()
    for k, tok in enumerate(s.split(" ")):
        if _NUMBER.match(tok):
            if k != 0:
                return False
            continue
        m = _SYMBOL.match(tok)
        if not m or m.group(1) in seen:
            return False
        seen.add(m.group(1))
    return True


class Checker:
    def __init__(self, f):
        self.f = f
        self.violations = []

    def bad(self, rule, where, what):
        assert rule in RULES, rule
        self.violations.append((rule, where, what))

    # --- /h5md -------------------------------------------------------------
    def metadata(self):
        f = self.f
        if "h5md" not in f or not isinstance(f["h5md"], h5py.Group):
            self.bad("root", "/h5md", "missing")
            return
        for g in STANDARD_ROOT:
            if g in f and not isinstance(f[g], h5py.Group):
                self.bad("root", f"/{g}", "is not a group")
        h = f["h5md"]
        if _int2(h, "version") != [1, 1]:
            self.bad("version", "/h5md", f"version = {h.attrs.get('version')!r}")
        a = h.get("author")
        if not isinstance(a, h5py.Group):
            self.bad("author", "/h5md/author", "missing")
        else:
            ok, name = _fixed_string_attr(a, "name")
            if not ok or not name.strip():
                self.bad("author", "/h5md/author", f"name = {name!r}")
            if "email" in a.attrs:
                ok, email = _fixed_string_attr(a, "email")
                if not ok or not re.match(r"^[^@\s]+@[^@\s]+\.[^@\s]+$", email or ""):
                    self.bad("author", "/h5md/author", f"email = {email!r}")
        c = h.get("creator")
        if not isinstance(c, h5py.Group):
            self.bad("creator", "/h5md/creator", "missing")
        else:
            for k in ("name", "version"):
                ok, v = _fixed_string_attr(c, k)
                if not ok or not v:
                    self.bad("creator", "/h5md/creator", f"{k} = {v!r}")
        mods = h.get("modules")
        if mods is not None:
            for name, m in mods.items():
                if not isinstance(m, h5py.Group) or _int2(m, "version") is None:
                    self.bad("modules", f"/h5md/modules/{name}", "no version Integer[2]")
            if "units" in mods:
                ok, _ = _scalar_string_attr(mods["units"], "system")
                if not ok:
                    self.bad("units-module", "/h5md/modules/units", "no scalar string system")

    # --- elements ------------------------------------------------------------
    def element(self, obj, where):
        """Checks an element; returns (rows or None, value dataset or None, step dataset or None)."""
        if isinstance(obj, h5py.Dataset):
            return None, obj, None
        names = set(obj.keys())
        if "step" not in names or "value" not in names or not names <= {"step", "time", "value"}:
            self.bad("element", where, f"a group holding {sorted(names)}, not step/time/value")
            return None, None, None
        step, value = obj["step"], obj["value"]
        if not isinstance(step, h5py.Dataset) or not isinstance(value, h5py.Dataset):
            self.bad("element", where, "step or value is not a dataset")
            return None, None, None
        rows = None
        if step.dtype.kind not in "iu":
            self.bad("step", where + "/step", f"type {step.dtype}")
        if step.shape == ():
            if "offset" in step.attrs and np.asarray(step.attrs["offset"]).dtype.kind not in "iu":
                self.bad("step", where + "/step", "offset is not Integer")
        elif len(step.shape) == 1:
            s = step[()]
            if len(s) > 1 and not np.all(np.diff(s) > 0):
                self.bad("step", where + "/step", "not strictly increasing")
            rows = len(s)
        else:
            self.bad("step", where + "/step", f"shape {step.shape}")
        if "time" in names:
            t = obj["time"]
            if not isinstance(t, h5py.Dataset) or t.dtype.kind not in "iuf" or t.shape != step.shape:
                self.bad("time", where + "/time", f"shape {getattr(t, 'shape', None)} for step {step.shape}")
            elif t.shape != () and len(t) > 1 and not np.all(np.diff(t[()]) >= 0):
                self.bad("time", where + "/time", "decreasing")
        if len(value.shape) < 1:
            self.bad("value", where + "/value", "scalar")
        elif rows is not None and value.shape[0] != rows:
            self.bad("value", where + "/value", f"{value.shape[0]} rows for {rows} steps")
        if "unit" in step.attrs:
            self.bad("unit-attribute", where + "/step", "step carries a unit")
        return rows, value, step

    def particles(self):
        f = self.f
        if "particles" not in f:
            return
        for gname, g in f["particles"].items():
            where = f"/particles/{gname}"
            if not isinstance(g, h5py.Group):
                self.bad("particles-box", where, "not a group")
                continue
            D = self.box(g, where)
            n_seen = {}
            for name, obj in g.items():
                if name == "box":
                    continue
                _, value, _ = self.element(obj, f"{where}/{name}")
                if value is None or name not in PER_PARTICLE:
                    continue
                shape = value.shape if isinstance(obj, h5py.Dataset) else value.shape[1:]
                if len(shape) < 1:
                    self.bad("particle-shape", f"{where}/{name}", f"shape {value.shape}")
                    continue
                n_seen[name] = shape[0]
                if name in VECTOR and D is not None and (len(shape) != 2 or shape[1] != D):
                    self.bad("particle-shape", f"{where}/{name}", f"shape {shape}, expected [N][{D}]")
                kinds = "iue" if name in ("species", "id") else "iuf"
                if value.dtype.kind not in kinds and not (name == "species" and h5py.check_enum_dtype(value.dtype)):
                    self.bad("position-type", f"{where}/{name}", f"type {value.dtype}")
            if len(set(n_seen.values())) > 1:
                self.bad("particle-shape", where, f"particle counts differ: {n_seen}")
            if "image" in g:
                if "position" not in g:
                    self.bad("image", f"{where}/image", "without position")
                elif isinstance(g["image"], h5py.Group) and isinstance(g["position"], h5py.Group):
                    for k in ("step", "time"):
                        if (k in g["image"]) != (k in g["position"]) or (
                                k in g["image"] and g["image"][k] != g["position"][k]):
                            self.bad("image", f"{where}/image/{k}", f"not a hard link to position/{k}")

    def box(self, g, where):
        b = g.get("box")
        if not isinstance(b, h5py.Group):
            self.bad("particles-box", where, "no box group")
            return None
        D = b.attrs.get("dimension")
        if D is None or np.asarray(D).shape != () or np.asarray(D).dtype.kind not in "iu" or int(D) not in (2, 3):
            self.bad("box-dimension", where + "/box", f"dimension = {D!r}")
            D = None
        else:
            D = int(D)
        bnd = None
        if "boundary" not in b.attrs:
            self.bad("box-boundary", where + "/box", "missing")
        else:
            aid = b.attrs.get_id("boundary")
            t = aid.get_type()
            vals = [x.decode() if isinstance(x, bytes) else str(x) for x in np.asarray(b.attrs["boundary"]).reshape(-1)]
            if not isinstance(t, h5py.h5t.TypeStringID) or t.is_variable_str() or len(aid.shape) != 1 or (
                    D is not None and aid.shape[0] != D) or any(v not in ("periodic", "none") for v in vals):
                self.bad("box-boundary", where + "/box", f"boundary = {vals}")
            bnd = vals
        if "edges" in b:
            e = b["edges"]
            if isinstance(e, h5py.Dataset):
                shape, kind = e.shape, e.dtype.kind
            else:
                _, v, _ = self.element(e, where + "/box/edges")
                shape, kind = (v.shape[1:], v.dtype.kind) if v is not None else ((), "?")
            if kind not in "iuf" or D is None or shape not in ((D,), (D, D)):
                self.bad("box-edges", where + "/box/edges", f"shape {shape}")
        elif bnd is None or any(v == "periodic" for v in bnd):
            self.bad("box-edges", where + "/box", "no edges for a periodic box")
        return D

    def observables(self):
        f = self.f
        if "observables" not in f:
            return
        groups = set(f["particles"].keys()) if "particles" in f else set()
        for name, obj in f["observables"].items():
            where = f"/observables/{name}"
            if isinstance(obj, h5py.Group) and "value" not in obj and "step" not in obj:
                if name not in groups:
                    self.bad("observables-groups", where, "a group that is neither an element nor a particle subset")
                for sub, o in obj.items():
                    if isinstance(o, h5py.Group) and "value" not in o:
                        self.bad("observables-groups", f"{where}/{sub}", "nested group that is not an element")
                    else:
                        self.element(o, f"{where}/{sub}")
            else:
                self.element(obj, where)

    # --- units ---------------------------------------------------------------
    def units(self):
        f = self.f
        has_module = "h5md" in f and "modules" in f["h5md"] and "units" in f["h5md"]["modules"]
        found = []

        def visit(name, obj):
            if "unit" in obj.attrs:
                found.append((name, obj))

        f.visititems(visit)
        for name, obj in found:
            where = "/" + name
            if not has_module:
                self.bad("units-need-module", where, "unit attribute without h5md/modules/units")
            ok, u = _scalar_string_attr(obj, "unit")
            if not ok or (u is not None and not u.isascii()):
                self.bad("unit-attribute", where, "not a scalar ASCII string")
                continue
            base = name.split("/")[-1]
            parent = obj.parent
            in_element = isinstance(parent, h5py.Group) and "value" in parent and "step" in parent
            if not isinstance(obj, h5py.Dataset) or (in_element and base not in ("time", "value")):
                self.bad("unit-attribute", where, "on something other than time, value or an element dataset")
            if not unit_string_ok(u):
                self.bad("unit-string", where, f"unit = {u!r}")


def check(path):
    """Violations of RULES by the H5MD file at `path`, as (rule, where, what)."""
    with h5py.File(path, "r", locking=False) as f:
        c = Checker(f)
        c.metadata()
        c.particles()
        c.observables()
        c.units()
        return c.violations


if __name__ == "__main__":
    import sys
    bad = 0
    for p in sys.argv[1:]:
        for rule, where, what in check(p):
            print(f"{p}: {where}: [{rule}] {what} -- rule: {RULES[rule]}")
            bad += 1
    sys.exit(1 if bad else 0)
