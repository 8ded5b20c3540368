"""UsdeSmcController alone, against an independent Python re-computation of eqs. (5), (9), (18)–(20)."""

import math

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from conftest import COMMAND, CONTROLLER, CTRL_OUT, STATE, LogCapture, RealIO, dispose, instantiate, new_instance

DEG_PER_RAD = 180.0 / math.pi

TABLE1 = dict(a=3.0, b=0.1, k1=[2.5, 2.5, 4.0], k2=[2.0, 2.0, 3.0], k3=[1.0, 1.0, 1.5],
              mu=[2.0, 2.0, 2.0], k=0.05, inertia=[0.23, 0.21, 0.39])

# A measurement and command with both signs of s among the axes and |s| large enough for the
# tanh/cosh terms (and the rad/deg choice) to matter.
MEAS = [0.1, -0.05, 0.6, 0.2, 0.1, -0.3]  # phi, theta, psi [rad], p, q, r [rad/s]
CMD = [0.05, 0.1, 0.7, 0.01, -0.02, 0.0, -0.003, 0.001, 0.0]  # x_d, x_d_dot, x_d_ddot


def euler_rates(phi, theta, p, q, r):
    """x2 = W(phi, theta) Omega of eq. (1)."""
    sf, cf, tt, ct = math.sin(phi), math.cos(phi), math.tan(theta), math.cos(theta)
    return np.array([p + sf * tt * q + cf * tt * r, cf * q - sf * r, (sf * q + cf * r) / ct])


def w_inv(phi, theta):
    sf, cf, st, ct = math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta)
    return np.array([[1.0, 0.0, -st], [0.0, cf, sf * ct], [0.0, -sf, cf * ct]])


def control_law(meas, cmd, g_hat, gain_units, par=TABLE1, printed_dhrl=False):
    """e, s (18), tau (20) with the DHRL in odd form, and M = I* W^-1 tau. SI in and out."""
    phi, theta, psi, p, q, r = meas
    x_d, x_d_dot, x_d_ddot = np.array(cmd[0:3]), np.array(cmd[3:6]), np.array(cmd[6:9])
    x2 = euler_rates(phi, theta, p, q, r)
    e = np.array([phi, theta, psi]) - x_d
    e_dot = x2 - x_d_dot
    mu = np.array(par["mu"])
    s = e_dot + mu * e
    c = DEG_PER_RAD if gain_units == 1 else 1.0
    sc = c * s  # the gains act on s in deg/s when gain_units = 1
    k1, k2, k3 = (np.array(par[n]) for n in ("k1", "k2", "k3"))
    second = k2 * (np.abs(sc) if printed_dhrl else sc) * np.cosh(par["b"] * sc)
    reaching = k1 * np.tanh(par["a"] * sc) + second + k3 * sc
    tau = x_d_ddot - mu * e_dot - np.asarray(g_hat) - reaching / c
    m = np.diag(par["inertia"]) @ w_inv(phi, theta) @ tau
    return dict(x2=x2, e=e, s=s, tau=tau, M=m)


class UsdeRecursion:
    """Exact ZOH filters x[n+1] = alpha x[n] + (1 - alpha) u[n], alpha = e^(-h/k), and
    G_hat = (x2 - x2f)/k_d - tau_f with k_d = h/(1 - alpha) of the last update (k before any)."""

    def __init__(self, k, x2_0):
        self.k, self.x2f, self.tau_f, self.k_d = k, np.array(x2_0, float), np.zeros(3), k

    def estimate(self, x2):
        return (x2 - self.x2f) / self.k_d - self.tau_f

    def update(self, x2, tau, h):
        alpha = math.exp(-h / self.k)
        one_minus = -math.expm1(-h / self.k)
        self.x2f = alpha * self.x2f + one_minus * x2
        self.tau_f = alpha * self.tau_f + one_minus * tau
        self.k_d = h / one_minus


@pytest.fixture
def controller(fmus):
    made = []

    def make(gain_units=0, parameters=None, inputs=None, log=None):
        f = fmus[CONTROLLER]
        s = instantiate(f, {"gain_units": gain_units, **(parameters or {})}, inputs=inputs, log=log)
        made.append(s)
        return s, RealIO(s, f.vrs(STATE + COMMAND)), RealIO(s, f.vrs(CTRL_OUT))

    yield make
    dispose(*made)


def split(out):
    """CTRL_OUT = M, G_hat, s, e, tau (3 each)."""
    o = np.array(out)
    return dict(M=o[0:3], G_hat=o[3:6], s=o[6:9], e=o[9:12], tau=o[12:15])


@pytest.mark.parametrize("gain_units", [0, 1])
def test_first_sample_matches_equations_18_to_20(controller, gain_units):
    # Initialised with the default (zero) inputs: the USDE must still start at the measurement of the
    # first communication point (x2f = x2(t0), tau_f = 0), so G_hat = 0 there.
    ctrl, inp, out = controller(gain_units)
    inp.set(MEAS + CMD)
    got = split(out.get())
    ref = control_law(MEAS, CMD, np.zeros(3), gain_units)
    assert np.array_equal(got["G_hat"], np.zeros(3))
    assert got["s"][0] > 0.1 and got["s"][1] < -0.1  # both signs of s are exercised
    for key in ("e", "s", "tau", "M"):
        np.testing.assert_allclose(got[key], ref[key], rtol=1e-12, atol=1e-13, err_msg=key)
    # Not the printed (even) eq. (13): that law gives a clearly different torque.
    printed = control_law(MEAS, CMD, np.zeros(3), gain_units, printed_dhrl=True)
    assert np.max(np.abs(printed["M"] - got["M"])) > 1e-2
    # Nor the other gain-unit convention.
    other = control_law(MEAS, CMD, np.zeros(3), 1 - gain_units)
    assert np.max(np.abs(other["M"] - got["M"])) > 1e-2


@pytest.mark.parametrize("gain_units", [0, 1])
@pytest.mark.parametrize("steps", [[1e-3] * 300, [1e-3, 4e-3, 1e-4, 1e-2, 2.5e-3] * 30])
def test_usde_recursion_with_constant_inputs(controller, gain_units, steps):
    ctrl, inp, out = controller(gain_units)
    inp.set(MEAS + CMD)
    x2 = control_law(MEAS, CMD, np.zeros(3), gain_units)["x2"]
    usde = UsdeRecursion(TABLE1["k"], x2)
    t, worst = 0.0, 0.0
    for h in steps:
        ref = control_law(MEAS, CMD, usde.estimate(x2), gain_units)
        got = split(out.get())
        for key in ("tau", "M"):
            worst = max(worst, float(np.max(np.abs(got[key] - ref[key]) / np.maximum(1.0, np.abs(ref[key])))))
        ctrl.doStep(t, h)
        usde.update(x2, ref["tau"], h)
        t += h
    g_ref = usde.estimate(x2)
    got = split(out.get())
    ref = control_law(MEAS, CMD, g_ref, gain_units)
    np.testing.assert_allclose(got["G_hat"], g_ref, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(got["M"], ref["M"], rtol=1e-10, atol=1e-12)
    assert worst < 1e-10
    # The estimate moved far from its initial 0 (with x2 constant it is -tau_f, tau_f -> tau).
    assert np.min(np.abs(got["G_hat"])) > 1e-2


def test_measurement_is_direct_feedthrough(controller):
    ctrl, inp, out = controller(0)
    inp.set(MEAS + CMD)
    m1 = split(out.get())["M"]
    moved = list(MEAS)
    moved[0] += 0.01
    inp.set(moved + CMD)
    m2 = split(out.get())["M"]  # no doStep in between
    ref = control_law(moved, CMD, np.zeros(3), 0)["M"]
    assert np.max(np.abs(m2 - m1)) > 1e-3
    np.testing.assert_allclose(m2, ref, rtol=1e-12, atol=1e-13)


def _init_must_fail(fmus, values):
    """Instantiate a fresh controller, set `values` in initialization mode and expect fmpy to raise."""
    f = fmus[CONTROLLER]
    log = LogCapture()
    s = new_instance(f, "bad", log)
    try:
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        with pytest.raises(FMICallException) as info:
            for name, value in values.items():
                v = f.vars[name]
                if v.type == "Integer":
                    s.setInteger([v.valueReference], [value])
                else:
                    s.setReal([v.valueReference], [value])
            s.exitInitializationMode()
        return info.value, log
    finally:
        s.freeInstance()


@pytest.mark.parametrize("name, value", [("k", 0.0), ("mu_1", -1.0), ("mu_1", 0.0), ("gain_units", 5)])
def test_invalid_parameter_fails_initialisation(fmus, name, value):
    # mu_1 = -1 is below the declared min = 0 and is already rejected by fmi2SetReal; k = 0 and
    # mu_1 = 0 pass the declared bounds and are rejected by fmi2ExitInitializationMode.
    err, log = _init_must_fail(fmus, {name: value})
    errors = log.messages(min_status=3)  # fmi2Error
    print(f"\n  {name} = {value}: {err}; log: {errors}")
    assert errors, f"no error was logged for {name} = {value}; log:\n{log}"
    assert any(name in m for m in errors), f"the error log does not name {name}:\n{log}"


def test_k3_below_half_is_only_a_warning(controller):
    log = LogCapture()
    ctrl, inp, out = controller(0, {"k3_1": 0.3}, log=log)  # must not raise
    warnings = log.messages(min_status=1)
    assert any("k3_1" in m for m in warnings), f"no k3_1 warning logged:\n{log}"
    assert not log.messages(min_status=2), f"more than a warning logged:\n{log}"
    inp.set(MEAS + CMD)
    par = dict(TABLE1, k3=[0.3, 1.0, 1.5])
    ref = control_law(MEAS, CMD, np.zeros(3), 0, par=par)
    np.testing.assert_allclose(split(out.get())["M"], ref["M"], rtol=1e-12, atol=1e-13)
    ctrl.doStep(0.0, 1e-3)  # and it steps
