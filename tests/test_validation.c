/* test_validation.c -- the band-passed RMS of validate and calibrate: a
 * sine inside the 0.5-15 Hz band keeps its RMS, one outside loses it, and
 * the start-up transient is left out. */
#include <math.h>
#include <stdio.h>

#include "testutil.h"
#include "validation.h"

#define FS 1000.0

/* The gain of the fourth-order Butterworth band-pass (a second-order low
 * pass moved to the band) at f: 1 / sqrt(1 + x^4), x = (f^2 - f0^2) / (f B),
 * f0^2 = lo hi, B = hi - lo. */
static double gain(double f)
{
    double x = (f * f - BAND_LO_HZ * BAND_HI_HZ) / (f * (BAND_HI_HZ - BAND_LO_HZ));
    return 1 / sqrt(1 + x * x * x * x);
}

/* The band RMS of A sin(2 pi f t) over `seconds`. */
static double sine_rms(double a, double f, double seconds)
{
    BandRms b;
    CHECK(band_rms_init(&b, FS) == 0, "1 kHz carries the band");
    for (long i = 0; i < (long)(seconds * FS); i++) band_rms_add(&b, a * sin(2 * M_PI * f * (double)i / FS));
    return band_rms(&b);
}

int main(void)
{
    const double a = 0.8, in_band = a / sqrt(2);
    /* at the band's centre the sine keeps its RMS; elsewhere the filter's
     * gain, the edges being the -3 dB points */
    CHECK_REL(sine_rms(a, sqrt(BAND_LO_HZ * BAND_HI_HZ), 30), in_band, 0.005, "the centre keeps its RMS");
    CHECK_REL(sine_rms(a, 8, 20), gain(8) * in_band, 0.005, "8 Hz");
    CHECK_REL(sine_rms(a, 15, 20), in_band / sqrt(2), 0.01, "15 Hz: -3 dB");
    CHECK_REL(sine_rms(a, 1, 30), gain(1) * in_band, 0.01, "1 Hz");
    CHECK(sine_rms(a, 60, 20) < 0.1 * in_band, "60 Hz is taken out");
    CHECK(sine_rms(a, 0.05, 60) < 0.1 * in_band, "0.05 Hz is taken out");
    BandRms b;
    CHECK(band_rms_init(&b, 25) == -1, "25 Hz sampling cannot carry a 15 Hz edge");
    /* a step: after SKIP_S its transient is gone, so the RMS is small */
    CHECK(band_rms_init(&b, FS) == 0, "init");
    for (long i = 0; i < (long)(10 * FS); i++) band_rms_add(&b, 1.0);
    CHECK(band_rms(&b) < 0.02, "a step's transient is left out: %g", band_rms(&b));
    return tu_done("test_validation");
}
