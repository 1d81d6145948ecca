"""Figures 3.8-3.11 of the thesis from sphi's filter library.

    python examples/filters.py [OUTDIR]      (default examples/out)

Writes fig3_8_filters.png (w and φ_2 for the rational kernel, p = 6 as in the thesis, and
p = 9), fig3_9_coefficients.png (c_dissip and c_instab against n for Wendland C6),
fig3_10_phi_hat.png (φ̂_n, n = 0..3) and fig3_11_identity.png (φ̂_n ŵ).
"""

import sys
import warnings
from pathlib import Path

import numpy as np

import sphi

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:  # pragma: no cover
    sys.exit("examples/filters.py needs matplotlib: pip install matplotlib")


def main(out: Path) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    written = []

    # Fig 3.8 / B.1: the convolution filter w_{h,p} and φ_{h,p,2}, h = 1
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=False)
    for ax, p in zip(axes, (6, 9)):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # p = 6 is even: app. B's warning, known here
            f = sphi.Filter("rational", p=p)
        r = np.linspace(-2, 2, 801)
        q = np.abs(r)
        ax.plot(r, f.w(q), "r", label=r"$w_{h,p}$")
        ax.plot(r, f.phi(q, 2), "b", label=r"$\varphi_{h,p,2}$")
        ax.axhline(0, color="k", lw=0.5)
        ax.set_title(f"rational kernel, p = {p}")
        ax.set_xlabel("r / h")
        ax.legend()
    fig.tight_layout()
    written.append(out / "fig3_8_filters.png")
    fig.savefig(written[-1], dpi=120)
    plt.close(fig)

    # Fig 3.9: c_dissip and c_instab (3.89)-(3.90) for Wendland C6 (caption: "C5", a typo)
    s = sphi.filter_spectrum("wendland-c6", order=3)
    n = np.arange(4)
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.plot(n, s["c_dissip"], "o-", label=r"$c_{n,\mathrm{dissip}}$")
    ax.plot(n, s["c_instab"], "s-", label=r"$c_{n,\mathrm{instab}}$")
    ax.set_xlabel("deconvolution order n")
    ax.set_xticks(n)
    ax.set_title(r"Wendland C6, $k_c^* = \pi$")
    ax.legend()
    fig.tight_layout()
    written.append(out / "fig3_9_coefficients.png")
    fig.savefig(written[-1], dpi=120)
    plt.close(fig)

    # Figs 3.10, 3.11: φ̂_n and φ̂_n ŵ for Wendland C6
    f = sphi.Filter("wendland-c6")
    k = np.linspace(0, 8, 321)
    w_hat = f.w_hat(k)
    for name, ylabel, fn in (
        ("fig3_10_phi_hat.png", r"$\hat\varphi_n(k^*)$", lambda m: f.phi_hat(k, m)),
        ("fig3_11_identity.png", r"$\hat\varphi_n(k^*)\,\hat w(k^*)$", lambda m: f.phi_hat(k, m) * w_hat),
    ):
        fig, ax = plt.subplots(figsize=(5, 4))
        for m in range(4):
            ax.plot(k, fn(m), "k-" if m == 0 else "-", label=f"n = {m}")
        ax.axhline(1, color="grey", lw=0.5)
        ax.set_xlabel(r"$k^* = kh$")
        ax.set_ylabel(ylabel)
        ax.set_title("Wendland C6")
        ax.legend()
        fig.tight_layout()
        written.append(out / name)
        fig.savefig(written[-1], dpi=120)
        plt.close(fig)
    return written


if __name__ == "__main__":
    target = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent / "out"
    for p in main(target):
        print(p)
