"""Where the solver's rule for plane walls comes from, and why it is used at q >= 1/2 only.

    pip install numpy sympy
    python benches/plane_wall_rule.py derive      # the weights, from the steady TRT solution (about a minute)
    python benches/plane_wall_rule.py stability   # spectral radius of the slit's update, per q and tau

``derive`` solves D3Q19 TRT (Lambda = 3/16, Guo forcing, linear equilibrium:
Stokes flow) for a steady flow along z that depends on x only, with every
population a polynomial of degree two in x. It then asks which linear rule

    f_j(x, t+1) = k1 A + k2 B + k3 C + k4 D,
    A = f_i(x), B = f_i(x - c_i), C = f_j(x), D = f_j(x - c_i)   (post-collision),

for a link from the node x = 0 along c_i = (1, 0, 1) into a wall at x = q,
holds on that solution exactly when c_i . u vanishes at the wall (its residual
a multiple of u(q)), for three values of tau at once. The answer is unique:
k1 = 2 / (1 + 2q), ..., that is (1 + kappa, kappa (1 + kappa), -kappa (3 + kappa),
kappa) with kappa = (1 - 2q) / (1 + 2q) (docs/flow.md, "Plane walls").

``stability`` builds the linear update of a slit of n nodes (halfway
bounce-back at x = -1/2, the rule at the other wall, fraction q of the last
link) as a matrix and prints its spectral radius: 1 means stable (the
neutral modes of mass and momentum), above 1 a mode that grows.
"""

import sys

C = [(0, 0, 0), (1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1), (1, 1, 0), (-1, -1, 0),
     (1, -1, 0), (-1, 1, 0), (1, 0, 1), (-1, 0, -1), (1, 0, -1), (-1, 0, 1), (0, 1, 1), (0, -1, -1), (0, 1, -1),
     (0, -1, 1)]
Q = 19
OPP = [0] + [i + 1 if i % 2 == 1 else i - 1 for i in range(1, Q)]


def derive():
    import sympy as sp

    w = [sp.Rational(1, 3)] + [sp.Rational(1, 18)] * 6 + [sp.Rational(1, 36)] * 12
    x, tau, g, q = sp.symbols("x tau g q")
    wp = 1 / tau
    wm = 1 / (sp.Rational(1, 2) + sp.Rational(3, 16) / (tau - sp.Rational(1, 2)))
    coef = [sp.symbols(f"a{k} b{k} c{k}") for k in range(Q)]
    f = [a + b * x + c * x**2 for a, b, c in coef]
    force = (0, 0, g)

    def collide(pop):
        rho = sum(pop)
        j = [sum(C[k][d] * pop[k] for k in range(Q)) + force[d] / 2 for d in range(3)]
        out = []
        for k in range(Q):
            cu = sum(C[k][d] * j[d] for d in range(3))
            cf = sum(C[k][d] * force[d] for d in range(3))
            plus, minus = (pop[k] + pop[OPP[k]]) / 2, (pop[k] - pop[OPP[k]]) / 2
            out.append(pop[k] - wp * (plus - w[k] * rho) - wm * (minus - 3 * w[k] * cu) + (1 - wm / 2) * 3 * w[k] * cf)
        return out

    post = collide(f)
    # Steady state: f_k(x) = post_k(x - c_kx), as polynomials in x.
    equations = []
    for k in range(Q):
        equations += sp.Poly(sp.expand(f[k] - post[k].subs(x, x - C[k][0])), x).all_coeffs()
    unknowns = [c for triple in coef for c in triple]
    solution = sp.solve(equations, unknowns, dict=True)[0]
    free = [u for u in unknowns if u not in solution]
    f = [sp.expand(p.subs(solution)) for p in f]
    post = [sp.expand(p.subs(solution)) for p in post]
    velocity = [sum(C[k][d] * f[k] for k in range(Q)) + force[d] / 2 for d in range(3)]
    print("u_z(x) =", sp.factor(sp.expand(velocity[2])), " (quadratic, curvature -g/nu, nu = (2 tau - 1)/6)")

    i = 11  # c_i = (1, 0, 1): the link crosses the wall x = q and carries the flow
    j = OPP[i]
    values = [post[i].subs(x, 0), post[i].subs(x, -1), post[j].subs(x, 0), post[j].subs(x, -1)]
    k = sp.symbols("k1:5")
    equations = []
    multipliers = []
    for n, t in enumerate([sp.Rational(4, 5), sp.Rational(13, 10), sp.Rational(7, 10)]):
        lam = sp.symbols(f"lam{n}_0:3")
        multipliers += list(lam)
        residual = sum(kk * v for kk, v in zip(k, values)) - f[j].subs(x, 0)
        residual -= sum(l * u.subs(x, q) for l, u in zip(lam, velocity))
        equations += sp.Poly(sp.expand(residual.subs(tau, t)), *free, g).coeffs()
    weights = sp.solve(equations, list(k) + multipliers, dict=True)
    for s in weights:
        print({str(name): sp.factor(s[name]) for name in k})
        kappa = (1 - 2 * q) / (1 + 2 * q)
        expected = [1 + kappa, kappa * (1 + kappa), -kappa * (3 + kappa), kappa]
        print("equal to (1 + kappa, kappa (1 + kappa), -kappa (3 + kappa), kappa):",
              all(sp.simplify(s[name] - e) == 0 for name, e in zip(k, expected)))


def stability():
    import numpy as np

    c = np.array(C)
    w = np.array([1 / 3] + [1 / 18] * 6 + [1 / 36] * 12)

    def collide(f, tau):
        wp, wm = 1 / tau, 1 / (0.5 + (3 / 16) / (tau - 0.5))
        rho, j = f.sum(0), c.T @ f
        fo = f[OPP]
        return f - wp * ((f + fo) / 2 - w[:, None] * rho) - wm * ((f - fo) / 2 - 3 * w[:, None] * (c @ j))

    def step(post, weights):
        n = post.shape[1]
        f = np.empty_like(post)
        for k in range(Q):
            if c[k][0] == 0:
                f[k] = post[k]
            elif c[k][0] == 1:
                f[k, 1:], f[k, 0] = post[k, :-1], post[OPP[k], 0]
            else:
                i, last = OPP[k], n - 1
                f[k, :-1] = post[k, 1:]
                values = [post[i, last], post[i, last - 1], post[k, last], post[k, last - 1]]
                f[k, last] = sum(a * v for a, v in zip(weights, values))
        return f

    def radius(weights, tau, n=8):
        size = Q * n
        m = np.zeros((size, size))
        for e in range(size):
            unit = np.zeros(size)
            unit[e] = 1.0
            m[:, e] = collide(step(unit.reshape(Q, n), weights), tau).ravel()
        return np.abs(np.linalg.eigvals(m)).max()

    rules = {
        "central (CLI)": lambda kap: [1, kap, -kap, 0],
        "plane rule": lambda kap: [1 + kap, kap * (1 + kap), -kap * (3 + kap), kap],
    }
    qs = [0.02, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.99]
    taus = [0.51, 0.52, 0.53, 0.54, 0.55, 0.6, 1.0, 1.5, 2.0, 3.0]
    print("spectral radius - 1 of the update of a slit of 8 nodes (modes uniform along the walls)")
    for name, rule in rules.items():
        print(f"\n{name}\n| tau | " + " | ".join(f"q = {q}" for q in qs) + " |")
        print("| --- " * (len(qs) + 1) + "|")
        for tau in taus:
            row = []
            for q in qs:
                kap = (1 - 2 * q) / (1 + 2 * q)
                row.append(radius(rule(kap), tau) - 1.0)
            print(f"| {tau} | " + " | ".join(f"{r:+.1e}" for r in row) + " |")

if __name__ == "__main__":
    {"derive": derive, "stability": stability}[sys.argv[1] if len(sys.argv) > 1 else "stability"]()
