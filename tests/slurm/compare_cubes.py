#!/usr/bin/python3
"""Compares two guideway result cubes dataset by dataset, bit for bit.

Usage: compare_cubes.py A.h5 B.h5
Every dataset (path, shape, dtype, and the bytes of its data; NaN equal to NaN of the same bits)
and every dataset attribute must be identical, and so must the root attributes except those that
record when and how a file was written (`created`, `history`; `shard` of a part; `journal_end`, the size of
the journal a single run assembled it from, which a merged cube does not have). Contract: a merged cube is
the cube a single machine writes (contract.md "guideway merge", issue 6). Exit 0 if identical,
1 (listing every difference) otherwise.
"""
import sys

import h5py
import numpy as np

# Root attributes allowed to differ between a merged cube and a single-machine run.
VOLATILE_ROOT_ATTRS = {"created", "shard", "journal_end", "history"}


def datasets(f):
    out = {}

    def visit(name, obj):
        if isinstance(obj, h5py.Dataset):
            out[name] = obj

    f.visititems(visit)
    return out


def same_value(a, b):
    a = np.asarray(a)
    b = np.asarray(b)
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    if a.dtype.kind in "fc":
        return a.tobytes() == b.tobytes()
    if a.dtype.kind == "O":
        return all(x == y for x, y in zip(a.ravel(), b.ravel()))
    return np.array_equal(a, b)


def attr_diffs(where, a, b, skip=()):
    diffs = []
    for key in sorted(set(a.keys()) | set(b.keys())):
        if key in skip:
            continue
        if key not in a or key not in b:
            diffs.append(f"{where}: attribute {key} only in {'B' if key not in a else 'A'}")
            continue
        va, vb = a[key], b[key]
        if isinstance(va, h5py.Reference) or isinstance(vb, h5py.Reference):
            continue
        try:
            ok = same_value(va, vb)
        except Exception:
            ok = False
        # DIMENSION_LIST / REFERENCE_LIST hold object references that differ between files.
        if not ok and key not in ("DIMENSION_LIST", "REFERENCE_LIST"):
            diffs.append(f"{where}: attribute {key}: {va!r} != {vb!r}")
    return diffs


def compare(path_a, path_b):
    diffs = []
    with h5py.File(path_a, "r") as fa, h5py.File(path_b, "r") as fb:
        diffs += attr_diffs("/", fa.attrs, fb.attrs, VOLATILE_ROOT_ATTRS)
        da, db = datasets(fa), datasets(fb)
        for name in sorted(set(da) | set(db)):
            if name not in da or name not in db:
                diffs.append(f"/{name}: only in {'B' if name not in da else 'A'}")
                continue
            a, b = da[name], db[name]
            if a.shape != b.shape or a.dtype != b.dtype:
                diffs.append(f"/{name}: shape/dtype {a.shape} {a.dtype} != {b.shape} {b.dtype}")
                continue
            va, vb = a[()], b[()]
            if not same_value(va, vb):
                n = "?"
                try:
                    n = int(np.sum(np.asarray(va) != np.asarray(vb)))
                except Exception:
                    pass
                diffs.append(f"/{name}: data differ ({n} elements)")
            diffs += attr_diffs(f"/{name}", a.attrs, b.attrs)
        count = len(da)
    for d in diffs:
        print(f"compare_cubes: {d}", file=sys.stderr)
    if not diffs:
        print(f"compare_cubes: {path_a} == {path_b} ({count} datasets, bit for bit)")
    return 0 if not diffs else 1


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(compare(sys.argv[1], sys.argv[2]))
