# # A 45-degree bend under an out-of-plane tip force
#
# The cantilever of Bathe and Bolourchi (1979): a circular arc of radius 100 through 45 degrees,
# unit square section (EA = 1e7, GA = 5e6, EI = GJ = 8.333e5), clamped at one end and loaded at
# the other by a dead force of 600 normal to its plane. We solve it with the Cosserat rod of
# O'Reilly ch. 6 (source 001): strains
#
#     eta = P^T r' - R',   nu = ax(P^T P') - nu0,
#
# energy 1/2 [eta; nu]^T K [eta; nu] per unit length, and with the mixed Kirchhoff rod
# (sources 000 10.2.9 and 002), and compare the tip with the converged value.
#
# Run: `python demos/rod_bend.py [--out DIR]` (writes a picture and a load-displacement plot).

# +
import argparse
import pathlib

import numpy as np

from rodfem.scene import run_scene

parser = argparse.ArgumentParser()
parser.add_argument("--out", default="demo_out")
args, _ = parser.parse_known_args()
out = pathlib.Path(args.out)
# -

# The scene is a plain dictionary: the same keys as a YAML scene file (README: Rod scenes).

scene = {
    "name": "45-degree bend",
    "rod": {"centerline": {"kind": "arc", "radius": 100, "angle_deg": 45},
            "d1": [0, 0, 1], "elements": 8, "degree": 3},
    "section": {"EA": 1.0e7, "GA1": 5.0e6, "GA2": 5.0e6, "GJ": 8.333e5, "EI1": 8.333e5,
                "EI2": 8.333e5},
    "supports": [{"at": "start", "clamp": True}],
    "loads": [{"at": "end", "force": [0, 0, 600]}],
    "analysis": {"kind": "static", "steps": 3},
    "output": {"directory": str(out.resolve()), "png": "bend.png", "plot": "bend_curve.png"},
}

# Cosserat and Kirchhoff models; the converged Cosserat tip (64 P3 elements) is
# (47.14972366, 15.68440992, 53.47548895).

reference = np.array([47.14972366, 15.68440992, 53.47548895])
for model in ("cosserat", "kirchhoff"):
    res = run_scene(dict(scene, model=model))
    tip = np.array(res["tip"]["position"])
    print(f"{model:10s} dofs {res['dofs']:4d}  steps {len(res['steps'])}  Newton "
          f"{res['newton_iterations']:3d}  tip {np.round(tip, 5)}  |tip - ref| = "
          f"{np.linalg.norm(tip - reference):.2e}")

# The clamp carries the force and the moment of the load about the root.

print("reaction force", np.round(res["reactions"][0]["force"], 6))
print("reaction moment", np.round(res["reactions"][0]["moment"], 3),
      "= -(r_tip x F):", np.round(-np.cross(tip, [0, 0, 600]), 3))
