"""Writes small cubes by hand with h5py, following contract.md "Result cube".

Not a substitute for the engine's cubes (test_plots.py runs `guideway run`): these exercise layouts
a small engine job may not produce (a zip block with text and numeric members, pending and failed
cells, a writer that records no `guideway_*` helper attributes), so the reader is checked against
the contract itself.
"""

import h5py
import numpy as np


def write(path, dims, outputs, status=None, errors=None, attrs=None, histories=None, harmonic=0, span=0):
    """dims: list of (name, values, units) for grid keys, or (zipname, {member: (values, units)}).

    outputs: name -> (array over sweep dims [+ trailing], trailing name or None, units).
    """
    with h5py.File(path, "w") as f:
        scales = []
        shape = []
        for d in dims:
            if isinstance(d[1], dict):
                name, members = d
                n = len(next(iter(members.values()))[0])
                s = f.create_dataset(name, data=np.arange(n, dtype=np.int64))
                s.make_scale(name)
                s.attrs["units"] = "1"
                for m, (values, units) in members.items():
                    if units is None:
                        ds = f.create_dataset(m, data=np.array(values, dtype=object),
                                              dtype=h5py.string_dtype())
                    else:
                        ds = f.create_dataset(m, data=np.asarray(values, float))
                        ds.attrs["units"] = units
                    ds.dims[0].attach_scale(s)
            else:
                name, values, units = d
                n = len(values)
                s = f.create_dataset(name, data=np.asarray(values, float))
                s.make_scale(name)
                s.attrs["units"] = units
            scales.append(s)
            shape.append(n)
        trailing = {}
        for tname, n in (("harmonic", harmonic), ("span", span)):
            if n:
                t = f.create_dataset(tname, data=np.arange(1, n + 1, dtype=np.int64))
                t.make_scale(tname)
                trailing[tname] = t

        def attach(ds, tail=None, tail_scale=None):
            for i, s in enumerate(scales):
                ds.dims[i].attach_scale(s)
            if tail_scale is not None:
                ds.dims[len(scales)].attach_scale(tail_scale)

        for name, (data, tail, units) in outputs.items():
            ds = f.create_dataset(name, data=np.asarray(data, float))
            ds.attrs["units"] = units
            ds.attrs["long_name"] = name
            attach(ds, tail, trailing.get(tail))
        st = f.create_dataset("status", data=np.ones(shape, np.uint8) if status is None
                              else np.asarray(status, np.uint8))
        st.attrs["flag_values"] = np.array([0, 1, 2], np.uint8)
        st.attrs["flag_meanings"] = "pending done failed"
        attach(st)
        cid = np.array([f"c{i:04d}" for i in range(int(np.prod(shape)))], dtype=object).reshape(shape)
        attach(f.create_dataset("case_id", data=cid, dtype=h5py.string_dtype()))
        err = np.full(shape, "", dtype=object) if errors is None else np.asarray(errors, dtype=object)
        attach(f.create_dataset("error", data=err, dtype=h5py.string_dtype()))
        if histories:
            g = f.create_group("histories")
            nmax = max(np.asarray(v).shape[-1] for v in histories.values())
            sample = g.create_dataset("sample", data=np.arange(nmax, dtype=np.int64))
            sample.make_scale("sample")
            for name, data in histories.items():
                ds = g.create_dataset(name, data=np.asarray(data, float))
                attach(ds, "sample", sample)
        f.attrs["guideway_format"] = 1
        for k, v in (attrs or {}).items():
            f.attrs[k] = v
