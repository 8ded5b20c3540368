"""QuadrotorAttitude alone (FMU2Slave): invariants and closed forms of eq. (1), exact landing, defaults."""

import math

import numpy as np
import pytest

from conftest import DISTURBANCE, PLANT, STATE, TORQUE, RealIO, dispose, instantiate

DEG = math.pi / 180.0
INERTIA = np.diag([0.262, 0.178, 0.486])


def rotation(phi, theta, psi):
    """Body -> Earth, R = Rz(psi) Ry(theta) Rx(phi)."""
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    rz = np.array([[cp, -sp, 0], [sp, cp, 0], [0, 0, 1]])
    ry = np.array([[ct, 0, st], [0, 1, 0], [-st, 0, ct]])
    rx = np.array([[1, 0, 0], [0, cf, -sf], [0, sf, cf]])
    return rz @ ry @ rx


@pytest.fixture
def plant_factory(fmus):
    made = []

    def make(parameters=None, **kw):
        s = instantiate(fmus[PLANT], parameters, **kw)
        made.append(s)
        return s, RealIO(s, fmus[PLANT].vrs(STATE)), RealIO(s, fmus[PLANT].vrs(TORQUE + DISTURBANCE))

    yield make
    dispose(*made)


@pytest.mark.parametrize(
    "inertia, attitude, rates",
    [
        ((0.262, 0.178, 0.486), (0.1, 0.2, 0.3), (0.4, -0.3, 0.6)),
        # Spin mostly about the intermediate axis (unstable: a full flip within 10 s).
        ((0.3, 0.2, 0.1), (0.0, 0.1, 0.0), (0.01, 1.0, 0.02)),
    ],
)
def test_torque_free_body_keeps_energy_and_angular_momentum(plant_factory, inertia, attitude, rates):
    params = dict(zip(("I_xx", "I_yy", "I_zz"), inertia))
    params.update(zip(("phi_0", "theta_0", "psi_0"), attitude))
    params.update(zip(("p_0", "q_0", "r_0"), rates))
    plant, out, _ = plant_factory(params)  # M = D = 0 (start values)
    inertia_m = np.diag(inertia)

    def invariants(y):
        omega = np.array(y[3:])
        return 0.5 * omega @ inertia_m @ omega, rotation(*y[:3]) @ inertia_m @ omega

    y0 = out.get()
    assert y0 == pytest.approx(list(attitude) + list(rates), abs=0, rel=0)  # exact initial state
    e0, l0 = invariants(y0)
    h, worst_e, worst_l = 1e-3, 0.0, 0.0
    for n in range(10_000):
        plant.doStep(n * h, h)
        e, l = invariants(out.get())
        worst_e = max(worst_e, abs(e - e0) / e0)
        worst_l = max(worst_l, np.linalg.norm(l - l0) / np.linalg.norm(l0))
    y = out.get()
    print(f"\n  I={inertia}: worst relative drift energy {worst_e:.2e}, momentum {worst_l:.2e}")
    assert worst_e < 1e-9
    assert worst_l < 1e-9
    # The body really tumbled: the body rates changed a lot (a frozen state would keep the invariants).
    assert np.linalg.norm(np.array(y[3:]) - np.array(rates)) > 0.1


@pytest.mark.parametrize("steps", [[1e-3] * 2000, [0.25, 0.0007, 0.3, 0.4493, 0.0123, 0.9877]])
def test_constant_torque_about_body_x_from_rest_matches_closed_form(plant_factory, steps):
    m_x = 0.05
    ixx = 0.262
    plant, out, inputs = plant_factory({"phi_0": 0.0, "theta_0": 0.0, "psi_0": 0.0})
    inputs.set([m_x, 0.0, 0.0, 0.0, 0.0, 0.0])
    t = 0.0
    for h in steps:
        plant.doStep(t, h)
        t += h
    phi, theta, psi, p, q, r = out.get()
    assert abs(t - 2.0) < 1e-12
    assert abs(p - m_x * t / ixx) < 1e-12
    assert abs(phi - m_x * t * t / (2 * ixx)) < 1e-12
    assert (theta, psi, q, r) == (0.0, 0.0, 0.0, 0.0)


def test_variable_steps_land_exactly_on_each_communication_point(plant_factory):
    """Torque M_x + D_x switched between steps of unequal lengths (some not multiples of h_max = 1 ms):
    the state after each step equals the closed form of the piecewise-constant-acceleration motion."""
    ixx = 0.262
    plant, out, inputs = plant_factory({"phi_0": 0.0, "theta_0": 0.0, "psi_0": 0.0})
    schedule = [(0.0013, 0.2, 0.0), (0.25, -0.1, 0.05), (0.0001, 0.3, 0.0), (0.0237, 0.0, -0.02),
                (1.0, 0.01, 0.0), (0.00999, -0.05, 0.0)]
    t, phi, p = 0.0, 0.0, 0.0
    for h, m_x, d_x in schedule:
        inputs.set([m_x, 0.0, 0.0, d_x, 0.0, 0.0])
        plant.doStep(t, h)
        acc = (m_x + d_x) / ixx
        phi, p = phi + p * h + 0.5 * acc * h * h, p + acc * h
        t += h
        y = out.get()
        assert abs(y[3] - p) < 1e-13, f"p after step to t={t}"
        assert abs(y[0] - phi) < 1e-13, f"phi after step to t={t}"


def test_outputs_have_no_direct_feedthrough(plant_factory):
    plant, out, inputs = plant_factory()
    before = out.get()
    inputs.set([5.0, -3.0, 2.0, 1.0, 1.0, 1.0])
    assert out.get() == before  # inputs only act through doStep
    plant.doStep(0.0, 1e-3)
    assert out.get() != before


def test_defaults_are_section_iv_a(fmus, plant_factory):
    plant, out, _ = plant_factory()
    f = fmus[PLANT]
    names = ["I_xx", "I_yy", "I_zz", "phi_0", "theta_0", "psi_0", "p_0", "q_0", "r_0"]
    values = dict(zip(names, plant.getReal(f.vrs(names))))
    expected = {"I_xx": 0.23 + 0.032, "I_yy": 0.21 - 0.032, "I_zz": 0.39 + 0.096,
                "phi_0": 5 * DEG, "theta_0": 5 * DEG, "psi_0": 35 * DEG, "p_0": 0.0, "q_0": 0.0, "r_0": 0.0}
    for n in names:
        assert values[n] == pytest.approx(expected[n], rel=1e-15, abs=1e-17), n
    assert values["I_xx"] == 0.262 and values["I_yy"] == 0.178 and values["I_zz"] == 0.486
    # The outputs at t = 0 are the initial state Θ(0) = [5, 5, 35] deg, Ω(0) = 0.
    assert out.get() == pytest.approx([5 * DEG, 5 * DEG, 35 * DEG, 0.0, 0.0, 0.0], rel=1e-15, abs=0)


def test_simulate_fmu_after_a_gimbal_lock_discard_names_the_cause(fmu_paths):
    """fmpy's simulate_fmu does not stop at fmi2Discard and sets the next inputs: that call fails, and
    its message says a discarded step came first (whose own message names the gimbal lock)."""
    from fmpy import simulate_fmu

    messages = []

    def logger(env, instance, status, category, message):
        messages.append((status, message.decode()))

    inputs = np.array([(0.0, 0.0), (10.0, 0.0)], dtype=[("time", float), ("M_y", float)])
    with pytest.raises(Exception):
        simulate_fmu(str(fmu_paths[PLANT]), start_values={"theta_0": math.radians(80), "q_0": 1.0},
                     stop_time=10.0, output_interval=0.1, input=inputs, logger=logger)
    discards = [m for s, m in messages if s == 2]
    errors = [m for s, m in messages if s == 3]
    assert discards and "gimbal lock" in discards[0], messages
    assert errors and "returned fmi2Discard" in errors[0] and "fmi2SetFMUstate" in errors[0], messages
