# Run by `yade -n -x jcfpm_steps.py PACKING STEPS` (see scripts/yade_compare.sh).
# Loads the packing written by `demcal simulate --packing-out`, bonds it with YADE's JCFpm model
# (Scholtes & Donze 2012) across the same gap tolerance, loads it between frictionless wall platens at
# the same strain rate and times STEPS steps. Prints one line: N interactions steps seconds ns/interaction-step.
import sys, time, math
from yade import ymport, utils

path, steps = sys.argv[1], int(sys.argv[2])
gap_ratio = float(sys.argv[3]) if len(sys.argv) > 3 else 0.1
strain_rate = float(sys.argv[4]) if len(sys.argv) > 4 else 0.5

O.materials.append(JCFpmMat(young=30e9, poisson=0.25, frictionAngle=math.radians(30), density=2650,
                            tensileStrength=10e6, cohesion=20e6, label='rock'))
O.materials.append(FrictMat(young=30e9, poisson=0.25, frictionAngle=0, density=0, label='platen'))
spheres = ymport.text(path, material='rock')
O.bodies.append(spheres)
zs = [b.state.pos[2] - b.shape.radius for b in O.bodies]
ze = [b.state.pos[2] + b.shape.radius for b in O.bodies]
rmin = min(b.shape.radius for b in O.bodies)
bottom = O.bodies.append(utils.wall(min(zs), axis=2, sense=1, material='platen'))
top = O.bodies.append(utils.wall(max(ze), axis=2, sense=-1, material='platen'))
h = max(ze) - min(zs)
factor = 1.0 + gap_ratio  # bond across gaps below ~gap_ratio * smallest diameter
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=factor, label='bo1'), Bo1_Wall_Aabb()]),
    InteractionLoop(
        [Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=factor, label='ig2'), Ig2_Wall_Sphere_ScGeom()],
        [Ip2_JCFpmMat_JCFpmMat_JCFpmPhys(cohesiveTresholdIteration=1), Ip2_FrictMat_FrictMat_FrictPhys()],
        [Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM(), Law2_ScGeom_FrictPhys_CundallStrack()]),
    NewtonIntegrator(damping=0.5),
]
O.dt = 0.5 * utils.PWaveTimeStep()
O.step()  # bonds are created at the first iteration
bo1.aabbEnlargeFactor = 1.0
ig2.interactionDetectionFactor = 1.0
v = 0.5 * strain_rate * h
for wid, s in ((bottom, 1.0), (top, -1.0)):
    O.bodies[wid].state.blockedDOFs = 'xyzXYZ'
    O.bodies[wid].state.vel = (0, 0, s * v)
O.run(200, True)  # warm up
n_int = O.interactions.countReal()
t0 = time.time()
O.run(steps, True)
dt = time.time() - t0
n_int = 0.5 * (n_int + O.interactions.countReal())
print("YADE_RESULT %d %d %d %.4f %.2f" % (len(spheres), n_int, steps, dt, 1e9 * dt / (n_int * steps)))
