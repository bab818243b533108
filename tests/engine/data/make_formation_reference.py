"""Regenerate formation_librcsc_reference.npz: librcsc's own FormationDT answers for the formation files.

Not run by the tests. Needs g++, boost headers and the librcsc sources HFO pins
(github.com/mhauskn/librcsc). Build the driver (formation_reference_driver.cpp) against
librcsc's rcsc/formation/*.cpp, rcsc/geom/*.cpp except test_*.cpp, and rcsc/ann/*.cpp,
plus a C file defining an empty ``void triangulate(char*, void*, void*, void*)`` (Shewchuk's
triangle library, linked by rcsc/geom/triangulation.cpp, unused by FormationDT):

    g++ -O2 -std=c++11 -I$LIBRCSC -o drv formation_reference_driver.cpp stub.o \
        $LIBRCSC/rcsc/formation/*.cpp $(ls $LIBRCSC/rcsc/geom/*.cpp | grep -v test_) \
        $LIBRCSC/rcsc/ann/*.cpp

then ``python make_formation_reference.py ./drv``. The driver prints the triangulation
(``T id v0 v1 v2`` in librcsc's id order) and, for each query point read from stdin,
``FormationDT::getPosition`` for unums 1..11 with 17 significant digits.
"""

import os
import subprocess
import sys

import numpy as np

import hfo_sim.engine.formation as F


def main(drv):
    rng = np.random.default_rng(20240611)
    out = {}
    for fid, name in enumerate(F.DT_FILES):
        tri = F.TRIANGULATIONS[fid]
        pts = list(rng.uniform([-60.0, -45.0], [60.0, 45.0], size=(40, 2)))
        pts += list(rng.uniform([-52.5, -34.0], [52.5, 34.0], size=(40, 2)))
        rows = list(tri.triangles.values())
        for i in rng.choice(len(rows), size=min(20, len(rows)), replace=False):
            a, b, c = (v.pos for v in rows[i].v)
            pts.append(((a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0))
            pts.append(((a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0))
        pts += [(100.0, 0.0), (-80.0, 50.0), (0.0, -70.0), (57.0, 20.0)]
        pts += [tuple(b) for b in F.DT_FORMATIONS[fid].balls]   # the samples themselves
        pts = np.array(pts, dtype=float)
        inp = "".join("%.17g %.17g\n" % (x, y) for x, y in pts)
        res = subprocess.run([drv, os.path.join(F.DATA_DIR, name)], input=inp, capture_output=True,
                             text=True, check=True).stdout.splitlines()
        out[f"tri_{fid}"] = np.array([[int(t) for t in l.split()[1:]] for l in res if l.startswith("T ")])
        q = np.array([[float(t) for t in l.split()[1:]] for l in res if l.startswith("Q ")])
        out[f"q_{fid}"] = q[:, :2]
        out[f"pos_{fid}"] = q[:, 2:].reshape(-1, 11, 2)
    np.savez_compressed(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                     "formation_librcsc_reference.npz"), **out)


if __name__ == "__main__":
    main(sys.argv[1])
