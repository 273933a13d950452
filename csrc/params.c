/* params.c -- track, wheel and Hertz contact quantities (paper eqs 37, 53). */
#include <math.h>
#include "wrcontact.h"

static int pos_finite(double x) { return isfinite(x) && x > 0.0; }

int wrc_system_check(const wrc_system *sys, int *bad)
{
    const double v[6] = {sys->track.EI, sys->track.rhoA, sys->track.kf,
                         sys->wheel.mw, sys->wheel.ksusp, sys->wheel.kH};
    for (int i = 0; i < 6; i++) {
        int ok = (i == 4) ? (isfinite(v[i]) && v[i] >= 0.0) : pos_finite(v[i]);
        if (!ok) {
            if (bad) *bad = i;
            return WRC_EDOM;
        }
    }
    return WRC_OK;
}

/* a = sqrt(EI/rhoA) [m^2/s] (eq 37; a length in eq 3 is a different a). */
double wrc_track_a(double EI, double rhoA) { return sqrt(EI / rhoA); }
/* b = sqrt(kf/EI) [1/m^2] (eq 37). */
double wrc_track_b(double EI, double kf) { return sqrt(kf / EI); }
/* Rail cut-off frequency sqrt(kf/rhoA) [rad/s]: b a. */
double wrc_track_cutoff(double rhoA, double kf) { return sqrt(kf / rhoA); }
/* beta = (kf/(4 EI))^(1/4) [1/m]. */
double wrc_track_beta(double EI, double kf) { return sqrt(sqrt(kf / (4.0 * EI))); }
/* beta/(2 kf) [m/N]. */
double wrc_track_static_receptance(double EI, double kf)
{
    return wrc_track_beta(EI, kf) / (2.0 * kf);
}

/* C_H = (2/3) E (R R_rail)^(1/4) / (1 - nu^2) [N/m^1.5]. */
double wrc_hertz_constant(double E, double nu, double R, double R_rail)
{
    return (2.0 / 3.0) * E * sqrt(sqrt(R * R_rail)) / (1.0 - nu * nu);
}

/* dF/d delta of F = C_H delta^1.5 at F = Q: 1.5 C_H^(2/3) Q^(1/3) [N/m]. */
double wrc_hertz_linearised(double C_H, double Q)
{
    return 1.5 * cbrt(C_H * C_H * Q);
}

/* Eq 53 [N/m]. */
double wrc_hertz_kH(double E, double nu, double Q, double R, double R_rail)
{
    double w = 1.0 - nu * nu;
    return cbrt(3.0 * E * E * Q * sqrt(R * R_rail) / (2.0 * w * w));
}
