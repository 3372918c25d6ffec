# SPDX-License-Identifier: MIT
"""Peer models for the spring-damper map benchmark (make bench).

Fits a generic scikit-learn model to the same training CSV tire-train reads,
tuned by 5-fold cross-validation over a grid, and reports its held-out
accuracy as key/value lines:

  model        nystroem:M | pipeline:M | krr | mlp:32-32
  fit_seconds  wall time of the grid search and the final fit (no imports, no I/O)
  cv_mse       best mean 5-fold validation MSE on z-scored outputs
  gamma        scikit-learn RBF gamma = 1 / (2 sigma^2), sigma in z-score units (- for mlp)
  alpha        ridge penalty (1 / gamma of the LSSVM objective; mlp: its L2 penalty)
  edge         which grid parameter sits on the edge of its grid (none if interior)
  warped       pipeline: the input columns given asinh (none if none)
  iterations   mlp: epochs of the final fit (early stopping)
  nrmse_Fx ... held-out RMSE / standard deviation of the test outputs

Models:
  nystroem:M   Nystroem(M, rbf) features + Ridge; 10 x 10 grid over gamma and alpha
  krr          dense KernelRidge (rbf, every training row); the same grid
  pipeline:M   the map's own input tricks on a generic pipeline: every z-scored
               input whose training rows reach beyond 6 standard deviations
               (max |z| > 6, tire-train's --warp rule) replaced by asinh(z),
               tire-train's warp with a = 1; then Nystroem(M, rbf) features of
               those inputs concatenated with the same inputs as linear
               features (tire-train's linear term), and Ridge over all of
               them (one penalty, intercept unpenalised); the same grid
  mlp:32-32    MLPRegressor, two tanh layers of 32, Adam, early stopping (10 %
               of the rows held out inside each fit; it stops after 100 epochs
               without a gain of 1e-8 in their R^2, scikit-learn's default
               1e-4 / 10 stops it after about a hundred, far from converged:
               3-5 % held-out NRMSE on seed 31), up to 5000 epochs; a 5-fold grid over its L2 penalty
               (1e-6, 1e-4, 1e-2)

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
    from sklearn.neural_network import MLPRegressor
    from sklearn.preprocessing import FunctionTransformer
    from sklearn.model_selection import GridSearchCV, KFold
    from sklearn.pipeline import FeatureUnion, Pipeline
except ImportError as e:
    sys.exit(f"bench-peer.py: {e}: install the Debian package python3-sklearn (run with /usr/bin/python3)")

HEADER = "dx_m,dz_m,dtheta_rad,dvx_mps,dvz_mps,domega_radps,p_kpa,Fx_N,Fz_N,M_Nm"
OUTPUTS = ("Fx", "Fz", "M")
# Grids: sigma from about 0.2 to 70 z-units, ridge penalty over nine decades.
GAMMAS = np.logspace(-4.0, 1.0, 10)
ALPHAS = np.logspace(-9.0, 0.0, 10)
# mlp: L2 penalties (scikit-learn's default is 1e-4).
MLP_ALPHAS = np.logspace(-6.0, -2.0, 3)
# pipeline: tire-train's warp rule (tools/train/tire-train.c WARP_TAIL, a = 1).
WARP_TAIL = 6.0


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
    ap.add_argument("--model", required=True, help="nystroem:M, pipeline:M (M components), krr (dense) or mlp:32-32")
    ap.add_argument("--jobs", type=int, default=2, help="parallel grid points (default 2)")
    ap.add_argument("--seed", type=int, default=1, help="fold shuffle and Nystroem sampling (default 1)")
    args = ap.parse_args()

    x, y = load(args.train)
    xt, yt = load(args.test)
    t0 = time.perf_counter()
    xm, xs = x.mean(axis=0), x.std(axis=0, ddof=1)
    ym, ys = y.mean(axis=0), y.std(axis=0, ddof=1)
    z, w = (x - xm) / xs, (y - ym) / ys
    warped = []
    axes = {"gamma": GAMMAS, "alpha": ALPHAS}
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
    elif args.model.startswith("pipeline:"):
        m = int(args.model.split(":", 1)[1])
        # decided on the whole training set, as tire-train does, before the folds
        warped = [i for i in range(z.shape[1]) if np.abs(z[:, i]).max() > WARP_TAIL]
        mask = np.zeros(z.shape[1], dtype=bool)
        mask[warped] = True

        def warp(a):
            a = np.array(a, dtype=float)
            a[:, mask] = np.arcsinh(a[:, mask])
            return a

        est = Pipeline([("warp", FunctionTransformer(warp)),
                        ("features", FeatureUnion([
                            ("map", Nystroem(kernel="rbf", n_components=m, random_state=args.seed)),
                            ("linear", FunctionTransformer())])),
                        ("ridge", Ridge())])
        grid = {"features__map__gamma": GAMMAS, "ridge__alpha": ALPHAS}
        keys = ("features__map__gamma", "ridge__alpha")
    elif args.model == "mlp:32-32":
        est = MLPRegressor(hidden_layer_sizes=(32, 32), activation="tanh", solver="adam",
                           early_stopping=True, validation_fraction=0.1, n_iter_no_change=100, tol=1e-8,
                           max_iter=5000, random_state=args.seed)
        grid = {"alpha": MLP_ALPHAS}
        keys = (None, "alpha")
        axes = {"alpha": MLP_ALPHAS}
    else:
        sys.exit(f"bench-peer.py: --model takes nystroem:M, pipeline:M, krr or mlp:32-32, not '{args.model}'")
    search = GridSearchCV(est, grid, cv=KFold(5, shuffle=True, random_state=args.seed),
                          scoring="neg_mean_squared_error", n_jobs=args.jobs)
    search.fit(z, w)
    pred = search.predict((xt - xm) / xs) * ys + ym
    seconds = time.perf_counter() - t0

    g, a = (search.best_params_[k] if k else None for k in keys)
    edge = [name for name, v in (("gamma", g), ("alpha", a))
            if name in axes and v in (axes[name][0], axes[name][-1])]
    print(f"model        {args.model}")
    print(f"fit_seconds  {seconds:.3f}")
    print(f"cv_mse       {-search.best_score_:.6e}")
    print(f"gamma        {'-' if g is None else f'{g:.6g}'}")
    print(f"alpha        {a:.6g}")
    print(f"edge         {','.join(edge) if edge else 'none'}")
    if args.model.startswith("pipeline:"):
        print(f"warped       {','.join(HEADER.split(',')[i] for i in warped) if warped else 'none'}")
    if args.model.startswith("mlp:"):
        print(f"iterations   {search.best_estimator_.n_iter_}")
    for o, name in enumerate(OUTPUTS):
        rmse = np.sqrt(np.mean((pred[:, o] - yt[:, o]) ** 2))
        print(f"nrmse_{name:<6} {rmse / yt[:, o].std():.5f}")


if __name__ == "__main__":
    main()
