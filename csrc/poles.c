/* poles.c -- singularities of the coupled system: the undamped trapped mode
 * on the imaginary axis and the damped contact resonance of the continued
 * transfer function in the left half-plane.  s [1/s], frequencies [rad/s]. */
#include <math.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_poly.h>
#include <gsl/gsl_roots.h>
#include "wrcontact.h"

/* Dt(i w) for 0 <= w < w_c is real: 1 + (k - m w^2)(1/kH + Rr(i w)). */
static double dt_axis(double w, void *p)
{
    const wrc_system *sys = p;
    return creal(wrc_Dt(sys, I * w));
}

int wrc_trapped_mode(const wrc_system *sys, double *wt)
{
    double wc = wrc_track_cutoff(sys->track.rhoA, sys->track.kf);
    double lo = sqrt(sys->wheel.ksusp / sys->wheel.mw);
    /* dt_axis(lo) = 1 > 0 and dt_axis -> -inf as w -> wc-: one sign change. */
    double hi = wc * (1.0 - 1e-12);
    if (!(lo < hi) || !(dt_axis(hi, (void *)sys) < 0.0)) return WRC_ENOCONV;
    gsl_function fn = {dt_axis, (void *)sys};
    gsl_root_fsolver *so = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!so) return WRC_ENOMEM;
    int status = gsl_root_fsolver_set(so, &fn, lo, hi);
    int it = 0;
    while (status == GSL_SUCCESS && it++ < 200) {
        status = gsl_root_fsolver_iterate(so);
        if (status) break;
        double a = gsl_root_fsolver_x_lower(so), b = gsl_root_fsolver_x_upper(so);
        if (gsl_root_test_interval(a, b, 0.0, 4.0 * 2.2e-16) == GSL_SUCCESS) break;
    }
    *wt = gsl_root_fsolver_root(so);
    gsl_root_fsolver_free(so);
    return (status == GSL_SUCCESS && it < 200) ? WRC_OK : WRC_ENOCONV;
}

/* Newton on the continued Dt from s. */
static int newton(const wrc_system *sys, double complex *s)
{
    double complex z = *s;
    for (int it = 0; it < 60; it++) {
        double complex f = wrc_Dt(sys, z), fp = wrc_Dt_ds(sys, z);
        if (!(isfinite(creal(fp)) && isfinite(cimag(fp))) || fp == 0.0) return WRC_ENOCONV;
        double complex dz = f / fp;
        z -= dz;
        if (cabs(dz) <= 1e-14 * cabs(z)) {
            *s = z;
            return WRC_OK;
        }
    }
    return WRC_ENOCONV;
}

/* For |s| >> w_c the continued receptance tends to c s^(-3/2) with
 * c = a^(3/2)/(2 sqrt2 EI) and s^(1/2) principal, so with s = x^2 the zeros
 * of Dt solve  x^4 + kH c x + (kH + k)/m = 0  (Re x > 0).  Its roots seed
 * Newton on the full Dt. */
int wrc_left_poles(const wrc_system *sys, double complex *p, size_t cap, size_t *n)
{
    double a = wrc_track_a(sys->track.EI, sys->track.rhoA);
    double c = a * sqrt(a) / (2.0 * WRC_SQRT2 * sys->track.EI);
    double m = sys->wheel.mw, kH = sys->wheel.kH, k = sys->wheel.ksusp;
    double coef[5] = {(kH + k) / m, kH * c, 0.0, 0.0, 1.0};
    double z[8];
    *n = 0;
    gsl_poly_complex_workspace *ws = gsl_poly_complex_workspace_alloc(5);
    if (!ws) return WRC_ENOMEM;
    int st = gsl_poly_complex_solve(coef, 5, ws, z);
    gsl_poly_complex_workspace_free(ws);
    if (st != GSL_SUCCESS) return WRC_ENOCONV;
    double wc = wrc_track_cutoff(sys->track.rhoA, sys->track.kf);
    int status = WRC_OK;
    for (int i = 0; i < 4; i++) {
        double complex x = z[2 * i] + I * z[2 * i + 1];
        if (!(creal(x) > 0.0 && cimag(x) > 0.0)) continue;
        double complex s = x * x;
        if (newton(sys, &s) != WRC_OK) {
            status = WRC_ENOCONV;
            continue;
        }
        /* keep genuine left-half-plane zeros above the cut, once */
        if (!(creal(s) < -1e-9 * cabs(s) && cimag(s) > wc)) continue;
        int dup = 0;
        for (size_t j = 0; j < *n; j++)
            if (cabs(p[j] - s) < 1e-8 * cabs(s)) dup = 1;
        if (dup) continue;
        if (*n < cap) p[*n] = s;
        (*n)++;
    }
    if (*n > cap) return WRC_ENOMEM;
    return status;
}
