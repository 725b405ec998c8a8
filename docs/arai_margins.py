"""Linear margins of Arai's Fig. 6 loop with a compliant gear (docs/arai.md, "Fig. 6").

The arm linearised at psi = 0.5 rad (Table I, joint-1 viscous friction on the rotor), the rotor
joined to link 1 by a spring and damper, sampled at 1 ms with a zero-order hold, velocities by
backward difference, law A(5) (psi') or A(8) (phi' from link 1 or from the motor), gains from a
triple pole (Kp times kp_factor). Prints where each loop loses stability. Needs numpy:
    python3 docs/arai_margins.py
"""
import math
import numpy as np

T = 1e-3


def expm(m):
    n = np.linalg.norm(m, 1)
    s = max(0, int(math.ceil(math.log2(n))) + 1) if n > 0 else 0
    a, e, term = m / 2**s, np.eye(len(m)), np.eye(len(m))
    for i in range(1, 30):
        term = term @ a / i
        e = e + term
    for _ in range(s):
        e = e @ e
    return e


def loop(law, pole=34.2, kf=1.0, jr=0.025, k=1e4, c=3.0, motor=False, delay=0, psi=0.5):
    m11 = 0.61 + 0.09 * math.cos(psi)
    m21, m22 = 0.03 + 0.045 * math.cos(psi), 0.03
    mi = np.linalg.inv(np.array([[m11 - jr, m21], [m21, m22]]))
    # x = [rotor, phi, psi, rotor', phi', psi']
    a, b = np.zeros((6, 6)), np.zeros(6)
    a[0, 3] = a[1, 4] = a[2, 5] = 1
    a[3, :5] = [-k / jr, k / jr, 0, -(2.2 + c) / jr, c / jr]
    b[3] = 1 / jr
    f = np.zeros((2, 6))
    f[0, [0, 1, 3, 4]] = [k, -k, c, -c]
    a[4:6, :] = mi @ f
    e = expm(np.block([[a * T, (b * T)[:, None]], [np.zeros((1, 7))]]))
    phi_d, gam = e[:6, :6], e[:6, 6]
    big_a = m21 - m11 * m22 / m21
    kv, kp, ki = 3 * pole * big_a, 3 * pole**2 * big_a * kf, pole**3 * big_a
    n = 9 + delay  # x, psi[k-1], phi_read[k-1], integral[k-1], delayed torques
    read = 0 if motor else 1
    row = np.zeros(n)
    row[2] += -kp - ki * T
    row[8] += ki
    if law == "5":
        row[2] += -kv / T
        row[6] += kv / T
    else:
        row[read] += (m21 / m22) * kv / T
        row[7] -= (m21 / m22) * kv / T
    cl = np.zeros((n, n))
    applied = row if delay == 0 else np.eye(n)[8 + delay]
    cl[:6, :] = np.outer(gam, applied)
    cl[:6, :6] += phi_d
    cl[6, 2], cl[7, read], cl[8, 2], cl[8, 8] = 1, 1, -T, 1
    if delay:
        cl[9, :] = row
        for j in range(1, delay):
            cl[9 + j, 8 + j] = 1
    return cl


def worst(**kw):
    """Largest closed-loop eigenvalue (the two at 1, phi and phi' of the drift, left out)."""
    ev = np.linalg.eigvals(loop(**kw))
    ev = ev[abs(ev - 1) > 1e-6]
    z = ev[np.argmax(abs(ev))]
    return abs(z), abs(np.angle(z)) / (2 * math.pi * T)


def limit(var, start, **kw):
    """The largest `var` (from `start`, up) that keeps the loop stable, and the frequency of the
    mode that goes unstable just beyond it."""
    ok = lambda v: worst(**{var: v}, **kw)[0] < 1
    if not ok(start):
        return 0.0, worst(**{var: start}, **kw)[1]
    hi = start
    while ok(hi) and hi < 1e3:
        hi *= 1.2
    lo = hi / 1.2
    for _ in range(40):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return lo, worst(**{var: hi * 1.01}, **kw)[1]


if __name__ == "__main__":
    print("link-side phi encoder (rotor 0.025, k 1e4, c 3): A(5) and A(8) are one loop")
    for kf in (1, 10):
        for delay in (0, 1):
            r5, r8 = worst(law="5", kf=kf, delay=delay), worst(law="8", kf=kf, delay=delay)
            print(f"  Kp x {kf}, delay {delay}: |z| A(5) {r5[0]:.6f}, A(8) {r8[0]:.6f}")
        print(f"  Kp x {kf}: A(5) stable to pole {limit('pole', 5, law='5', kf=kf)[0]:.1f}")
    for k, c in ((1e4, 1.0), (5e3, 1.0), (3e3, 1.0)):
        p5 = limit("pole", 5, law="5", k=k, c=c)
        f8 = limit("kf", 1, law="8", k=k, c=c)
        print(f"  k {k:.0f}, c {c}: A(5) stable to pole {p5[0]:.1f}; A(8) to Kp x {f8[0]:.2f}")
    print("motor-side phi encoder (k 1e4): A(8) feeds back the rotor's rate")
    for jr in (0.025, 0.05, 0.075, 0.1):
        for c in (3.0, 5.7):
            p5 = limit("pole", 5, law="5", jr=jr, c=c)
            f8 = limit("kf", 1, law="8", motor=True, jr=jr, c=c)
            p8 = limit("pole", 5, law="8", motor=True, jr=jr, c=c)
            ratio = f8[0] * (34.2 / p5[0]) ** 2 if p5[0] else float("nan")
            print(
                f"  rotor {jr}, c {c}: A(5) stable to pole {p5[0]:.1f} ({p5[1]:.0f} Hz); "
                f"A(8) at pole 34.2 to Kp x {f8[0]:.2f} ({f8[1]:.0f} Hz) = {ratio:.1f} x A(5)'s "
                f"onset Kp; A(8) stable to pole {p8[0]:.1f} ({p8[1]:.0f} Hz)"
            )
