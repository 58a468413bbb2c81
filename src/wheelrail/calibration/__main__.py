"""``python -m wheelrail.calibration``: the feature fits (printed as TOML coefficients) and the wet-set studies.

Usage::

    python -m wheelrail.calibration wet          # refit the wet set to the paper's Fig. 8 features
    python -m wheelrail.calibration film         # fit the film set (removal by frictional work) to the same
    python -m wheelrail.calibration mixed        # fit the mixed-lubrication set (wet-mixed) to the same
    python -m wheelrail.calibration dry          # refit the dry set to typical dry-rail creep curves
    python -m wheelrail.calibration low --peak 0.06   # a low-adhesion test set: the dry law scaled to a peak
    python -m wheelrail.calibration boiling      # the wet target with the transition held at 100 °C
    python -m wheelrail.calibration robustness [--params SET]    # features over entry temperature and speed
    python -m wheelrail.calibration regularisation [--params SET]  # μ and T against grid, per regularisation
    python -m wheelrail.calibration contact      # wet and wet-film features on the KP and the exact contact
    python -m wheelrail.calibration figure --out PATH.png    # curves of the wet sets over entry T and speed
    python -m wheelrail.calibration peaks --out PATH.png     # wet peaks over speed and water temperature
"""

from __future__ import annotations

import argparse

from wheelrail.calibration import features, studies


def _print_coefficients(coeffs):
    print("[coefficients]")
    for k, v in coeffs.items():
        print(f"{k} = {v!r}" if isinstance(v, str) else f"{k} = {v:.6g}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument(
        "job",
        choices=[
            "wet",
            "film",
            "mixed",
            "dry",
            "low",
            "boiling",
            "robustness",
            "regularisation",
            "contact",
            "figure",
            "peaks",
        ],  # fmt: skip
    )
    ap.add_argument("--peak", type=float, default=0.06, help="peak adhesion of a low-adhesion set (job low)")
    ap.add_argument("--maxiter", type=int, default=600)
    ap.add_argument("--params", default="wet", help="parameter set of the studies (default wet)")
    ap.add_argument("--out", default="wet-sets.png", help="figure path (job figure)")
    args = ap.parse_args(argv)
    if args.job == "peaks":
        from wheelrail.plotting.calibration import plot_wet_peaks

        plot_wet_peaks(studies.wet_peaks(), args.out)
        print(f"wrote {args.out}")
    elif args.job == "figure":
        from wheelrail.plotting.calibration import plot_wet_sets

        plot_wet_sets(studies.wet_set_curves(sets=("wet", "wet-film", "wet-mixed")), args.out)
        print(f"wrote {args.out}")
    elif args.job == "contact":
        print(studies.contact_markdown(studies.contact_features()))
    elif args.job == "robustness":
        print(studies.robustness_markdown(studies.wet_robustness(args.params)))
    elif args.job == "regularisation":
        print(studies.regularisation_markdown(studies.regularisation_study(args.params)))
    elif args.job == "low":
        coeffs, got = features.calibrate_low(args.peak)
        print(f"# the dry set's layer scaled to a peak of {got:.4f} at 100 km/h (target {args.peak})")
        _print_coefficients(coeffs)
    elif args.job == "boiling":
        coeffs, feats, fun = features.calibrate_boiling()
        print(f"# transition held at {features.BOILING}; objective {fun:.4g}; features {feats}")
        _print_coefficients(coeffs)
    else:
        fit = {"wet": features.calibrate_wet, "film": features.calibrate_film, "dry": features.calibrate_dry,
               "mixed": features.calibrate_mixed}  # fmt: skip
        coeffs, res = fit[args.job](maxiter=args.maxiter)
        print(f"# objective {res.fun:.4g} after {res.nit} iterations")
        _print_coefficients(coeffs)


if __name__ == "__main__":
    main()
