"""Influence numbers of the elastic half-space on a rectangular grid, and their FFT products.

Part of railsim's exact solver (:mod:`railsim.contact.exact`, where the theory, the
conventions and the references are): the Boussinesq and Cerruti solutions integrated
over each rectangular element in closed form, their spectra for the zero-padded FFT
convolution (DC-FFT, Liu, Wang & Liu, Wear 243, 2000), cached per grid.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.fft as sfft
from numba import njit

# --------------------------------------------------------------------------- influence numbers


def _rect_integral(F, xo, yo, dx, dy):
    """Double difference of the antiderivative F over [xo -+ dx/2] x [yo -+ dy/2]."""
    x1, x2 = xo - 0.5 * dx, xo + 0.5 * dx
    y1, y2 = yo - 0.5 * dy, yo + 0.5 * dy
    return F(x2, y2) - F(x1, y2) - F(x2, y1) + F(x1, y1)


def _xasinh(x, y):
    """x asinh(y/|x|), 0 at x = 0."""
    ax = np.abs(x)
    with np.errstate(divide="ignore", invalid="ignore"):
        v = x * np.arcsinh(y / ax)
    return np.where(ax > 0.0, v, 0.0)


def _F_xx(x, y):
    """Antiderivative of x^2 / r^3 (d2F/dxdy), up to functions of x or y alone."""
    return _xasinh(y, x)


def _F_yy(x, y):
    """Antiderivative of y^2 / r^3."""
    return _xasinh(x, y)


def _F_xy(x, y):
    """Antiderivative of x y / r^3."""
    return -np.hypot(x, y)


@dataclass(frozen=True)
class Influence:
    """Influence numbers of one grid and their FFT spectra (computed once).

    Attributes
    ----------
    nx, ny : int
        Elements along x and y.
    dx, dy : float
        Element size [m].
    G, nu : float
        Shear modulus [Pa] and Poisson's ratio [-] of both bodies.
    ann : ndarray, shape (2 ny - 1, 2 nx - 1)
        Normal influence numbers [m/Pa]: ``ann[ny-1+dj, nx-1+di]`` is the
        normal displacement difference at offset (di dx, dj dy) from unit
        pressure on an element.
    bxx, bxy, byy : ndarray, shape (2 ny - 1, 2 nx - 1)
        Steady-rolling kernels [1/Pa]: micro-slip per unit traction,
        ``B(d) = [A(d) - A(d + dx e_x)] / dx`` of the tangential influence
        numbers (see the module docstring).
    fnn, fxx, fxy, fyy : ndarray
        rfft2 spectra of the zero-padded, wrapped kernels (2 ny x 2 nx).

    Notes
    -----
    The products transform only what is needed: the real transform along x of
    the ny rows that carry data, the complex one along y of the padded columns,
    and back only the ny rows kept (:meth:`_forward`, :meth:`_inverse`): a
    quarter less work than full 2 ny x 2 nx transforms, the same numbers to
    rounding.
    """

    nx: int
    ny: int
    dx: float
    dy: float
    G: float
    nu: float
    ann: np.ndarray = field(repr=False)
    bxx: np.ndarray = field(repr=False)
    bxy: np.ndarray = field(repr=False)
    byy: np.ndarray = field(repr=False)
    fnn: np.ndarray = field(repr=False)
    fxx: np.ndarray = field(repr=False)
    fxy: np.ndarray = field(repr=False)
    fyy: np.ndarray = field(repr=False)

    def _forward(self, p):
        """Spectrum of ``p`` (shape (..., ny, nx)) zero-padded to 2 ny x 2 nx, as rfft2 gives it."""
        q = sfft.rfft(p, n=2 * self.nx, axis=-1)
        return sfft.fft(q, n=2 * self.ny, axis=-2, overwrite_x=True)

    def _inverse(self, q):
        """The (..., ny, nx) corner of the inverse of a 2 ny x 2 nx half spectrum (irfft2)."""
        r = sfft.ifft(q, axis=-2, overwrite_x=True)[..., :self.ny, :]
        return sfft.irfft(r, n=2 * self.nx, axis=-1)[..., :self.nx]

    def conv(self, spec, p):
        """Discrete convolution ``sum_J K(I - J) p_J`` on the grid (DC-FFT, Liu et al. 2000)."""
        return self._inverse(self._forward(p) * spec)

    def normal_displacement(self, pn):
        """Normal displacement difference [m] of the pressure ``pn`` [Pa]."""
        return self.conv(self.fnn, pn)

    def slip_product(self, p):
        """Micro-slip ``B * p`` [-] of stacked tractions.

        Parameters
        ----------
        p : ndarray, shape (2, ny, nx)
            Tractions (px, py) [Pa].

        Returns
        -------
        ndarray, shape (2, ny, nx)
            The x and y micro-slip of the tractions alone (no rigid slip).
        """
        q = self._forward(p)
        out = np.empty_like(q)
        _slip_spectrum(self.fxx, self.fxy, self.fyy, q, out)
        return self._inverse(out)

    def slip(self, px, py, wx, wy):
        """Micro-slip ``s = w + B * p`` [-] of tractions (px, py) [Pa] and rigid slip (wx, wy)."""
        s = self.slip_product(np.stack([px, py]))
        return wx + s[0], wy + s[1]


@njit(cache=True)
def _slip_spectrum(fxx, fxy, fyy, q, out):
    """Spectrum of the slip product: ``out = [[fxx, fxy], [fxy, fyy]] q`` per frequency.

    Parameters
    ----------
    fxx, fxy, fyy : ndarray of complex, shape (2 ny, nx + 1)
        Kernel spectra (:class:`Influence`).
    q : ndarray of complex, shape (2, 2 ny, nx + 1)
        Spectra of the x and y tractions.
    out : ndarray of complex, shape (2, 2 ny, nx + 1)
        Output (may be ``q`` itself).
    """
    m0, m1 = fxx.shape
    for a in range(m0):
        for b in range(m1):
            qx = q[0, a, b]
            qy = q[1, a, b]
            out[0, a, b] = fxx[a, b] * qx + fxy[a, b] * qy
            out[1, a, b] = fxy[a, b] * qx + fyy[a, b] * qy


def _spectrum(k, nx, ny):
    """rfft2 of kernel ``k`` (offsets -(n-1)..(n-1)) wrapped into a 2 ny x 2 nx array."""
    w = np.zeros((2 * ny, 2 * nx))
    w[:ny, :nx] = k[ny - 1:, nx - 1:]
    w[:ny, nx + 1:] = k[ny - 1:, :nx - 1]
    w[ny + 1:, :nx] = k[:ny - 1, nx - 1:]
    w[ny + 1:, nx + 1:] = k[:ny - 1, :nx - 1]
    return np.fft.rfft2(w)


_CACHE: dict = {}


def influence_coefficients(nx, ny, dx, dy, G, nu):
    """Influence numbers of piecewise-constant tractions on a rectangular grid.

    Parameters
    ----------
    nx, ny : int
        Number of elements along x (rolling direction) and y.
    dx, dy : float
        Element size [m].
    G : float
        Shear modulus of both bodies [Pa].
    nu : float
        Poisson's ratio of both bodies [-].

    Returns
    -------
    Influence
        Kernels and their spectra. Cached per (nx, ny, dx, dy, G, nu) (the last
        few grids).

    Notes
    -----
    Boussinesq and Cerruti point-force solutions (Johnson 1985, eqs. (3.19),
    (3.20)) integrated over the element in closed form (Love 1929; Kalker
    1990, §5.1), doubled for the displacement difference of two identical
    half-spaces; the normal-tangential coupling vanishes (K = 0, see the
    module docstring).
    """
    key = (int(nx), int(ny), float(dx), float(dy), float(G), float(nu))
    hit = _CACHE.get(key)
    if hit is not None:
        return hit
    nx, ny = key[0], key[1]
    di = np.arange(-(nx - 1), nx + 1)           # one extra offset for the upwind shift
    dj = np.arange(-(ny - 1), ny)
    xo = di[None, :] * dx
    yo = dj[:, None] * dy
    ixx = _rect_integral(_F_xx, xo, yo, dx, dy)
    iyy = _rect_integral(_F_yy, xo, yo, dx, dy)
    ixy = _rect_integral(_F_xy, xo, yo, dx, dy)
    i1 = ixx + iyy
    c = 1.0 / (np.pi * G)
    ann = (c * (1.0 - nu) * i1)[:, :-1]
    axx = c * ((1.0 - nu) * i1 + nu * ixx)
    ayy = c * ((1.0 - nu) * i1 + nu * iyy)
    axy = c * nu * ixy
    # B(d) = [A(d) - A(d + dx)] / dx on offsets -(nx-1)..(nx-1)
    bxx = (axx[:, :-1] - axx[:, 1:]) / dx
    byy = (ayy[:, :-1] - ayy[:, 1:]) / dx
    bxy = (axy[:, :-1] - axy[:, 1:]) / dx
    inf = Influence(nx, ny, float(dx), float(dy), float(G), float(nu), ann, bxx, bxy, byy,
                    _spectrum(ann, nx, ny), _spectrum(bxx, nx, ny), _spectrum(bxy, nx, ny),
                    _spectrum(byy, nx, ny))
    if len(_CACHE) >= 8:
        _CACHE.pop(next(iter(_CACHE)))
    _CACHE[key] = inf
    return inf
