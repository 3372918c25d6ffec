# SPDX-License-Identifier: MIT
"""Peer kernel-ridge models for the spring-damper map benchmark (make bench).

Fits a generic scikit-learn model to the same training CSV tire-train reads,
tuned by a 10 x 10 grid over the RBF width and the ridge penalty with 5-fold
cross-validation, and reports its held-out accuracy as key/value lines:

  model        nystroem:64 | krr
  fit_seconds  wall time of the grid search and the final fit (no imports, no I/O)
  cv_mse       best mean 5-fold validation MSE on z-scored outputs
  gamma        scikit-learn RBF gamma = 1 / (2 sigma^2), sigma in z-score units
  alpha        ridge penalty (1 / gamma of the LSSVM objective)
  edge         which grid parameter sits on the edge of its grid (none if interior)
  nrmse_Fx ... held-out RMSE / standard deviation of the test outputs

Inputs and outputs are z-scored with the training set's mean and standard
deviation, as tire-train does. A benchmark only: the product never needs it.
Needs Debian's python3-sklearn (run with /usr/bin/python3).
"""

import argparse
import sys
import time

try:
    import numpy as np
    from sklearn.kernel_approximation import Nystroem
    from sklearn.kernel_ridge import KernelRidge
    from sklearn.linear_model import Ridge
    from sklearn.model_selection import GridSearchCV, KFold
    from sklearn.pipeline import Pipeline
except ImportError as e:
    sys.exit(f"bench-peer.py: {e}: install the Debian package python3-sklearn (run with /usr/bin/python3)")

HEADER = "dx_m,dz_m,dtheta_rad,dvx_mps,dvz_mps,domega_radps,p_kpa,Fx_N,Fz_N,M_Nm"
OUTPUTS = ("Fx", "Fz", "M")
# Grids: sigma from about 0.2 to 70 z-units, ridge penalty over nine decades.
GAMMAS = np.logspace(-4.0, 1.0, 10)
ALPHAS = np.logspace(-9.0, 0.0, 10)


def load(path):
    with open(path, encoding="ascii") as f:
        header = f.readline().strip()
    if header != HEADER:
        sys.exit(f"bench-peer.py: {path}:1: header must be exactly '{HEADER}'")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return data[:, :7], data[:, 7:]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--train", required=True, help="training CSV (tire-datagen columns)")
    ap.add_argument("--test", required=True, help="held-out CSV")
    ap.add_argument("--model", required=True, help="nystroem:M (M components) or krr (dense)")
    ap.add_argument("--jobs", type=int, default=2, help="parallel grid points (default 2)")
    ap.add_argument("--seed", type=int, default=1, help="fold shuffle and Nystroem sampling (default 1)")
    args = ap.parse_args()

    x, y = load(args.train)
    xt, yt = load(args.test)
    t0 = time.perf_counter()
    xm, xs = x.mean(axis=0), x.std(axis=0, ddof=1)
    ym, ys = y.mean(axis=0), y.std(axis=0, ddof=1)
    z, w = (x - xm) / xs, (y - ym) / ys
    if args.model == "krr":
        est = KernelRidge(kernel="rbf")
        grid = {"gamma": GAMMAS, "alpha": ALPHAS}
        keys = ("gamma", "alpha")
    elif args.model.startswith("nystroem:"):
        m = int(args.model.split(":", 1)[1])
        est = Pipeline([("map", Nystroem(kernel="rbf", n_components=m, random_state=args.seed)),
                        ("ridge", Ridge())])
        grid = {"map__gamma": GAMMAS, "ridge__alpha": ALPHAS}
        keys = ("map__gamma", "ridge__alpha")
    else:
        sys.exit(f"bench-peer.py: --model takes nystroem:M or krr, not '{args.model}'")
    search = GridSearchCV(est, grid, cv=KFold(5, shuffle=True, random_state=args.seed),
                          scoring="neg_mean_squared_error", n_jobs=args.jobs)
    search.fit(z, w)
    pred = search.predict((xt - xm) / xs) * ys + ym
    seconds = time.perf_counter() - t0

    g, a = (search.best_params_[k] for k in keys)
    edge = [name for name, v, axis in (("gamma", g, GAMMAS), ("alpha", a, ALPHAS)) if v in (axis[0], axis[-1])]
    print(f"model        {args.model}")
    print(f"fit_seconds  {seconds:.3f}")
    print(f"cv_mse       {-search.best_score_:.6e}")
    print(f"gamma        {g:.6g}")
    print(f"alpha        {a:.6g}")
    print(f"edge         {','.join(edge) if edge else 'none'}")
    for o, name in enumerate(OUTPUTS):
        rmse = np.sqrt(np.mean((pred[:, o] - yt[:, o]) ** 2))
        print(f"nrmse_{name:<6} {rmse / yt[:, o].std():.5f}")


if __name__ == "__main__":
    main()
