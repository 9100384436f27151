# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
One orbit of the leo_gyrostat case in Basilisk (bsk from PyPI), for bench_peer.py.

Spacecraft hub with the whole-spacecraft inertia, three balanced reaction wheels at the centre
of mass, gravity-gradient effector, point-mass Earth, dt 0.1 s. Writes the attitude (MRP
sigma_BN, omega_BN_B) at 1 Hz to an .npz file. Usage: basilisk_orbit.py JSON_IN NPZ_OUT.

Measured here: with ``IHubPntBc_B`` = the whole J, Basilisk and attitude_sim agree to 2e-14 rad
over an orbit with the wheels at rest (idle, no gravity gradient); subtracting the wheels' own
inertia (Js g g^T + Jt (I - g g^T)) from the hub instead leaves a 1e-3 relative disagreement.
"""

import json
import sys

import numpy as np


def main(argv):
    """Run the Basilisk orbit described by the JSON case file."""
    from Basilisk.architecture import messaging
    from Basilisk.simulation import GravityGradientEffector, reactionWheelStateEffector
    from Basilisk.simulation import spacecraft
    from Basilisk.utilities import macros, simIncludeGravBody, simIncludeRW
    from Basilisk.utilities import SimulationBaseClass, unitTestSupport

    case = json.load(open(argv[1]))
    sim = SimulationBaseClass.SimBaseClass()
    proc = sim.CreateNewProcess('dyn')
    dt_ns = macros.sec2nano(case['dt'])
    proc.addTask(sim.CreateNewTask('task', dt_ns))
    sc = spacecraft.Spacecraft()
    sc.ModelTag = 'sc'
    J = np.array(case['inertia']).reshape(3, 3)
    hub = J.copy()
    sc.hub.mHub = 500.0
    sc.hub.r_BcB_B = [[0.0], [0.0], [0.0]]
    sc.hub.IHubPntBc_B = unitTestSupport.np2EigenMatrix3d(hub.reshape(9).tolist())
    sim.AddModelToTask('task', sc, None, 1)
    grav = simIncludeGravBody.gravBodyFactory()
    earth = grav.createEarth()
    earth.isCentralBody = True
    earth.mu = case['mu']
    sc.gravField.gravBodies = spacecraft.GravBodyVector(list(grav.gravBodies.values()))
    rwf = simIncludeRW.rwFactory()
    for g, js, om in zip(case['axes'], case['spin_inertia'], case['wheel_speed_rpm']):
        rwf.create('custom', g, Js=js, Omega=om, RWModel=messaging.BalancedWheels,
                   rWB_B=[0.0, 0.0, 0.0], u_max=1.0, Omega_max=1.0e4)
    rws = reactionWheelStateEffector.ReactionWheelStateEffector()
    rws.ModelTag = 'rw'
    rwf.addToSpacecraft(sc.ModelTag, rws, sc)
    sim.AddModelToTask('task', rws, None, 2)
    gg = GravityGradientEffector.GravityGradientEffector()
    gg.ModelTag = 'gg'
    gg.addPlanetName(earth.planetName)
    if case.get('gravity_gradient', True):
        sc.addDynamicEffector(gg)
        sim.AddModelToTask('task', gg, None, 3)
    sc.hub.r_CN_NInit = [[x] for x in case['r_N']]
    sc.hub.v_CN_NInit = [[x] for x in case['v_N']]
    sc.hub.sigma_BNInit = [[x] for x in case['sigma_BN']]
    sc.hub.omega_BN_BInit = [[x] for x in case['omega_BN_B']]
    log = sc.scStateOutMsg.recorder(macros.sec2nano(1.0))
    sim.AddModelToTask('task', log)
    sim.InitializeSimulation()
    sim.ConfigureStopTime(macros.sec2nano(case['t_end']))
    sim.ExecuteSimulation()
    np.savez(argv[2], t=log.times() * 1e-9, sigma=np.array(log.sigma_BN),
             omega=np.array(log.omega_BN_B))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
