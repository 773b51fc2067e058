/* test_sweep_grid.c -- a sweep's grid: lists and ranges expand to the values
 * they say, variants number with the last axis fastest, the seed axis
 * folds into points, and the shards deal every variant to exactly one. */
#include <stdio.h>
#include <string.h>

#include "sweep.h"
#include "testutil.h"

static void test_grid(void)
{
    Sweep s;
    char err[256] = "", name[256];
    sweep_init(&s);
    CHECK(sweep_add(&s, "road.speed=10:30:10", err, sizeof err) == 0, "range: %s", err);
    CHECK(sweep_add(&s, "road.seed=1:3", err, sizeof err) == 0, "seed range: %s", err);
    CHECK(sweep_add(&s, "mpc.horizon=5,20", err, sizeof err) == 0, "list: %s", err);
    CHECK(s.naxes == 3 && s.size == 18 && s.seed_axis == 1, "3 x 3 x 2 variants, seed axis 1");
    CHECK(s.axes[0].n == 3 && strcmp(s.axes[0].values[2], "30") == 0, "10:30:10 is 10, 20, 30");
    /* variant 7 = speed 1, seed 0, horizon 1: the last axis varies fastest */
    CHECK(sweep_coord(&s, 7, 0) == 1 && sweep_coord(&s, 7, 1) == 0 && sweep_coord(&s, 7, 2) == 1, "coords of 7");
    sweep_name(&s, 7, 1, name, sizeof name);
    CHECK(strcmp(name, "road.speed=20 road.seed=1 mpc.horizon=20") == 0, "name of 7: %s", name);
    sweep_name(&s, 7, 0, name, sizeof name);
    CHECK(strcmp(name, "road.speed=20 mpc.horizon=20") == 0, "its point's name: %s", name);
    CHECK(sweep_npoints(&s) == 6, "6 points of 3 seeds");
    for (long v = 0; v < s.size; v++) {
        long p = sweep_point(&s, v), k = sweep_coord(&s, v, s.seed_axis);
        CHECK(sweep_variant(&s, p, k) == v, "variant %ld is point %ld, seed %ld", v, p, k);
    }
    sweep_free(&s);

    sweep_init(&s);
    CHECK(sweep_add(&s, "road.speed=log:1:100:3", err, sizeof err) == 0 && s.axes[0].n == 3 &&
              strcmp(s.axes[0].values[1], "10") == 0,
          "log:1:100:3 is 1, 10, 100");
    CHECK(sweep_add(&s, "road.speed=1,2", err, sizeof err) == -1 && strstr(err, "swept twice"), "repeated: %s",
          err);
    CHECK(sweep_add(&s, "a=1:1000000", err, sizeof err) == -1 && strstr(err, "more than"), "too many: %s", err);
    CHECK(sweep_add(&s, "b=3:1", err, sizeof err) == -1 && strstr(err, "does not go"), "backwards: %s", err);
    CHECK(s.naxes == 1 && s.size == 3, "a refused axis leaves the grid as it was");
    sweep_free(&s);
}

static void test_shards(void)
{
    char err[256] = "";
    long k, n;
    CHECK(sweep_shard("2/8", &k, &n, err, sizeof err) == 0 && k == 2 && n == 8, "2/8");
    CHECK(sweep_shard("0/8", &k, &n, err, sizeof err) == -1, "shards count from 1: %s", err);
    CHECK(sweep_shard("9/8", &k, &n, err, sizeof err) == -1, "K beyond N");
    CHECK(sweep_shard("2", &k, &n, err, sizeof err) == -1, "no N");
    /* every variant in exactly one shard, the shards within one of each
     * other */
    for (n = 1; n <= 7; n++) {
        long count[8] = { 0 }, lo = 1000, hi = 0;
        for (long v = 0; v < 100; v++) {
            int in = 0;
            for (k = 1; k <= n; k++)
                if (sweep_in_shard(v, k, n)) in++, count[k]++;
            CHECK(in == 1, "variant %ld in %d of %ld shards", v, in, n);
        }
        for (k = 1; k <= n; k++) lo = count[k] < lo ? count[k] : lo, hi = count[k] > hi ? count[k] : hi;
        CHECK(hi - lo <= 1, "%ld shards of 100: %ld to %ld", n, lo, hi);
    }
}

int main(void)
{
    test_grid();
    test_shards();
    return tu_done("test_sweep_grid");
}
