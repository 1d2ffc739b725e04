"""Side by side with OpenSeesPy: a moving constant force on a simply supported beam.

Both programs solve the same problem at the same accuracy: the verification beam of
``railbridge.verification.cases`` (25 m, EI = 8e9 N m², 10 t/m), 80 elements, lumped masses,
Newmark average acceleration with Δt = T₁/400, a 100 kN force at speed parameter α = 0.5,
spread to the two nodes of its element by linear interpolation (in OpenSees, one ``Path``
time series per node). The dynamic amplification of each is compared with Frýba's series,
and the wall times are compared. Needs ``pip install ".[bench]"`` (openseespy; on Debian it
also needs ``libblas3`` and ``liblapack3``).
"""

from __future__ import annotations

import time

import numpy as np

from railbridge.model.scenario import Scenario
from railbridge.solve.simulate import simulate
from railbridge.verification import cases
from railbridge.verification.references import moving_force_midspan

#: What to do when OpenSeesPy's compiled library cannot be loaded: it needs the system's
#: reference BLAS and LAPACK (``libblas.so.3``, ``liblapack.so.3``), which pip does not install.
SYSTEM_LIBRARIES_HINT = "on Debian/Ubuntu: apt-get install libblas3 liblapack3"


def unavailable() -> str | None:
    """Why OpenSeesPy cannot be used here, in one line with what to do; None if it can.

    OpenSeesPy wraps the real error of its compiled library (e.g. ``libblas.so.3: cannot open
    shared object file``) in a generic RuntimeError, so the innermost error is the reason.
    """
    try:
        import openseespy.opensees  # noqa: F401
    except ModuleNotFoundError as error:
        if error.name is not None and error.name.split(".")[0] == "openseespy":
            return 'openseespy is not installed; python -m pip install ".[bench]"'
        return f"{error}; {SYSTEM_LIBRARIES_HINT}"
    except Exception as error:  # OpenSeesPy raises RuntimeError for a library it cannot load
        innermost: BaseException = error
        while (inner := innermost.__cause__ or innermost.__context__) is not None:
            innermost = inner
        return f"{innermost}; {SYSTEM_LIBRARIES_HINT}"
    return None


def _problem(alpha: float = 0.5) -> tuple[float, float, int]:
    omega1 = (np.pi / cases.LENGTH) ** 2 * np.sqrt(cases.EI / cases.MASS)
    speed = alpha * omega1 * cases.LENGTH / np.pi
    dt = 2 * np.pi / omega1 / cases.STEPS_PER_PERIOD
    steps = int(np.floor(cases.LENGTH / speed / dt))
    return speed, dt, steps


def run_opensees(segments: int, speed: float, dt: float, steps: int) -> np.ndarray:
    """Midspan deflection history from OpenSeesPy (downward positive)."""
    import openseespy.opensees as ops

    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    ls = cases.LENGTH / segments
    for node in range(segments + 1):
        ops.node(node, node * ls, 0.0)
        mass = cases.MASS * ls if 0 < node < segments else 0.0
        ops.mass(node, mass, mass, 0.0)
    ops.fix(0, 1, 1, 0)
    ops.fix(segments, 0, 1, 0)
    ops.geomTransf("Linear", 1)
    area = 1.0e3  # axially rigid; only bending matters
    for element in range(segments):
        ops.element("elasticBeamColumn", element, element, element + 1, area, cases.EI, 1.0, 1)
    times = np.arange(steps + 1) * dt
    x = speed * times
    for node in range(1, segments):
        hat = np.clip(1.0 - np.abs(x - node * ls) / ls, 0.0, None)
        ops.timeSeries("Path", node, "-dt", dt, "-values", *(-cases.FORCE * hat).tolist())
        ops.pattern("Plain", node, node)
        ops.load(node, 0.0, 1.0, 0.0)
    ops.constraints("Plain")
    ops.numberer("RCM")
    ops.system("BandGeneral")
    ops.test("NormDispIncr", 1e-12, 10)
    ops.algorithm("Linear")
    ops.integrator("Newmark", 0.5, 0.25)
    ops.analysis("Transient")
    middle = segments // 2
    history = np.zeros(steps + 1)
    for step in range(1, steps + 1):
        ops.analyze(1, dt)
        history[step] = -ops.nodeDisp(middle, 2)
    return history


def compare(quick: bool = False) -> None:
    """Run both, print accuracy against Frýba and the time ratio."""
    speed, dt, steps = _problem()
    segments = cases.SEGMENTS
    static = cases.FORCE * cases.LENGTH**3 / (48.0 * cases.EI)
    times = np.arange(steps + 1) * dt
    reference = (
        moving_force_midspan(
            cases.FORCE, speed, cases.LENGTH, cases.EI, cases.MASS, 0.0, times
        ).max()
        / static
    )
    span = cases.beam(segments=segments)
    from railbridge.model.loads import moving_forces

    scenario = Scenario(
        span=span,
        train=moving_forces([cases.FORCE], [], cases.GRAVITY),
        speed=speed,
        time_step=dt,
        gravity=cases.GRAVITY,
        run_out=0.0,
    )
    simulate(scenario)  # compiled before timing
    repeat = 1 if quick else 3
    ours_time = min(_timed(lambda: simulate(scenario)) for _ in range(repeat))
    ours = cases.beam_midspan(simulate(scenario)).max() / static
    start = time.perf_counter()
    theirs_history = run_opensees(segments, speed, dt, steps)
    theirs_time = time.perf_counter() - start
    theirs = theirs_history.max() / static
    print("\nOpenSeesPy side by side: moving force, 80 elements, dt = T1/400, alpha = 0.5")
    print(f"  Fryba DAF {reference:.5f}")
    print(
        f"  railbridge DAF {ours:.5f} (error {abs(ours / reference - 1):.2e}) in {ours_time:.3f} s"
    )
    print(
        f"  OpenSeesPy DAF {theirs:.5f} (error {abs(theirs / reference - 1):.2e}) "
        f"in {theirs_time:.3f} s"
    )
    print(f"  ratio OpenSeesPy / railbridge: {theirs_time / ours_time:.1f}")


def _timed(function: object) -> float:
    start = time.perf_counter()
    function()  # type: ignore[operator]
    return time.perf_counter() - start


if __name__ == "__main__":
    compare()
