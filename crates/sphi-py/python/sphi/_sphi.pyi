"""Type stubs of the native module sphi._sphi."""

from typing import Any, Optional

import numpy as np
import numpy.typing as npt

__version__: str
KERNELS: tuple[str, ...]

def filter_moments(
    kernel: str = "rational",
    p: Optional[int] = None,
    order: int = 4,
    dim: int = 2,
    deconvolution: str = "exact",
    cutoff: Optional[float] = None,
) -> dict[str, Any]: ...
def filter_spectrum(
    kernel: str = "rational",
    p: Optional[int] = None,
    order: int = 4,
    dim: int = 2,
    kc: float = ...,
    deconvolution: str = "exact",
    cutoff: Optional[float] = None,
) -> dict[str, Any]: ...
def cli(argv: list[str]) -> int: ...

class Filter:
    """A convolution filter w(q), q = r/h, normalised in `dim` dimensions, with its
    approximate deconvolution filters φ_n (3.78). All functions take numpy float arrays."""

    name: str
    dim: int
    support: float
    alpha: float
    max_order: int
    def __init__(self, kernel: str = "rational", p: Optional[int] = None, dim: int = 2, cutoff: Optional[float] = None) -> None: ...
    def w(self, q: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
    def dw(self, q: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
    def laplacian(self, q: npt.NDArray[np.float64], k: int) -> npt.NDArray[np.float64]: ...
    def phi(self, q: npt.NDArray[np.float64], n: int, deconvolution: str = "exact") -> npt.NDArray[np.float64]: ...
    def dphi(self, q: npt.NDArray[np.float64], n: int, deconvolution: str = "exact") -> npt.NDArray[np.float64]: ...
    def w_hat(self, k: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
    def phi_hat(self, k: npt.NDArray[np.float64], n: int, deconvolution: str = "exact") -> npt.NDArray[np.float64]: ...
    def moments(self, kmax: int) -> npt.NDArray[np.float64]: ...
