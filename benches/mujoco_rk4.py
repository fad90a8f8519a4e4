"""The paper's double pendulum on a cart in MuJoCo, passive for 5 s from
eq. (34), RK4 at dt = 1e-4: the wall time of 50 000 steps (one mj_step call
with nstep, so no Python runs per step). The reference `dipc bench
--controller none --t-end 5 --rtol 1e-13 --atol 1e-13 --solver dop853` is
compared with in docs/performance.md's table; `.ci/bench` installs MuJoCo
from PyPI into target/mujoco-venv and runs this beside it.

Same masses, lengths and inertias as the paper (Params::paper); the links'
inertia about the hinge axis is theirs, the two others are set small (a
planar model has no use for them); contacts are off."""
import time, math, statistics
import mujoco

XML = """
<mujoco>
  <option timestep="1e-4" integrator="RK4" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <worldbody>
    <body name="cart">
      <joint name="x" type="slide" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="1.1" diaginertia="1e-3 1e-3 1e-3"/>
      <body name="link1">
        <joint name="th1" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0.312" mass="0.2" diaginertia="0.0028392 0.0028392 1e-6"/>
        <body name="link2" pos="0 0 0.395">
          <joint name="th2" type="hinge" axis="0 1 0"/>
          <inertial pos="0 0 0.237" mass="0.1" diaginertia="0.0016644 0.0016644 1e-6"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
"""

m = mujoco.MjModel.from_xml_string(XML)
d = mujoco.MjData(m)
times = []
for run in range(7):
    mujoco.mj_resetData(m, d)
    d.qpos[:] = [0.0, 1.45 - math.pi / 2, -2.0 * math.pi / 3]
    t0 = time.perf_counter()
    mujoco.mj_step(m, d, nstep=50_000)  # in C: no Python call per step
    times.append((time.perf_counter() - t0) * 1e3)
print(f"mujoco {mujoco.__version__} RK4 dt 1e-4, 5 s passive: median_ms={statistics.median(times):.1f} min_ms={min(times):.1f} t={d.time:.4f}")
