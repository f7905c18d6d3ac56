/* The C API (include/texsim/texsim.h) from plain C: errors, the stages called one by one
 * composing to the pixel's colour on every pixel of a regression scene, and properties of each
 * stage derived from its definition (docs/stage_*.md), not from the code.
 * Usage: test_capi SOURCE_DIR */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "texsim/texsim.h"

static int failures = 0;

#define EXPECT(cond)                                                                               \
    do {                                                                                           \
        if (!(cond)) {                                                                             \
            fprintf(stderr, "%s:%d: failed: %s (last error: %s)\n", __FILE__, __LINE__, #cond,     \
                    texsim_last_error());                                                          \
            ++failures;                                                                            \
        }                                                                                          \
    } while (0)

static char* path_of(const char* dir, const char* rel) {
    char* p = malloc(strlen(dir) + strlen(rel) + 2);
    sprintf(p, "%s/%s", dir, rel);
    return p;
}

/* The model of scene `rel` (under the source folder) with the default configuration, or NULL
   (a failure counted) when it cannot be made. */
static texsim_model* open_model(const char* dir, const char* rel) {
    char* scene = path_of(dir, rel);
    texsim_model* m = NULL;
    EXPECT(texsim_model_create(scene, NULL, &m) == TEXSIM_OK);
    free(scene);
    return m;
}

static void errors(const char* dir) {
    texsim_model* m = (texsim_model*)1;
    char* missing = path_of(dir, "scenes/regress/no_such_scene.json");
    EXPECT(texsim_model_create(missing, NULL, &m) == TEXSIM_BAD_INPUT);
    EXPECT(m == NULL);
    EXPECT(strstr(texsim_last_error(), "no_such_scene.json") != NULL);
    free(missing);
    EXPECT(texsim_model_create(NULL, NULL, &m) == TEXSIM_BAD_ARGUMENT);
    texsim_scene_info info;
    EXPECT(texsim_scene(NULL, &info) == TEXSIM_BAD_ARGUMENT);
}

/* The stages one by one for the texture of `object` at (x, y); returns the filter's colour. */
static void chain(const texsim_model* m, int object, int x, int y, texsim_filter_out* out) {
    texsim_numerators n;
    texsim_perspective_out p;
    texsim_lod_out l;
    texsim_address_out a;
    EXPECT(texsim_numerators_at(m, object, TEXSIM_TEXTURE, x, y, &n) == TEXSIM_OK);
    EXPECT(texsim_perspective(m, object, TEXSIM_TEXTURE, &n, &p) == TEXSIM_OK);
    EXPECT(texsim_lod(m, object, TEXSIM_TEXTURE, p.w_mant_raw, p.w_exp, x, y, &l) == TEXSIM_OK);
    EXPECT(texsim_address(m, object, TEXSIM_TEXTURE, p.u_raw, p.v_raw, &l, &a) == TEXSIM_OK);
    EXPECT(texsim_filter(m, object, TEXSIM_TEXTURE, &a, l.gamma_raw, out) == TEXSIM_OK);
}

static void stages(const char* dir) {
    texsim_model* m = open_model(dir, "scenes/regress/plane_checker.json");
    if (!m) return;
    texsim_scene_info info;
    EXPECT(texsim_scene(m, &info) == TEXSIM_OK);
    EXPECT(info.objects == 1 && info.width > 0 && info.height > 0);

    /* Every textured pixel: the stages called one by one give the pixel's colour. */
    int textured = 0;
    for (int y = 0; y < info.height; ++y)
        for (int x = 0; x < info.width; ++x) {
            texsim_pixel_out px;
            EXPECT(texsim_pixel(m, x, y, &px) == TEXSIM_OK);
            if (px.object < 0) continue;
            texsim_filter_out f;
            chain(m, px.object, x, y, &f);
            EXPECT(memcmp(f.rgba, px.rgba, 4) == 0);
            ++textured;
        }
    EXPECT(textured > info.width * info.height / 4);

    /* Perspective: u = N_u/N_w and v = N_v/N_w do not change when every numerator doubles;
     * W = N_w doubles, its mantissa the same, its exponent one more. */
    texsim_numerators n;
    texsim_perspective_out p1, p2;
    EXPECT(texsim_numerators_at(m, 0, TEXSIM_TEXTURE, info.width / 2, info.height - 1, &n) ==
           TEXSIM_OK);
    EXPECT(texsim_perspective(m, 0, TEXSIM_TEXTURE, &n, &p1) == TEXSIM_OK);
    texsim_numerators n2 = {2 * n.n_u, 2 * n.n_v, 2 * n.n_w};
    EXPECT(texsim_perspective(m, 0, TEXSIM_TEXTURE, &n2, &p2) == TEXSIM_OK);
    EXPECT(p1.flags == 0);
    EXPECT(p2.u_raw == p1.u_raw && p2.v_raw == p1.v_raw);
    EXPECT(p2.w_mant_raw == p1.w_mant_raw && p2.w_exp == p1.w_exp + 1);

    /* LOD: λ = K − 2·log2 W, so doubling W (exponent + 1, the same mantissa) lowers λ by
     * exactly 2 levels (2·256 in s5.8), wherever λ is neither clamped to min_lod (flag 2) nor
     * saturated to s5.8's ends; the default max_lod lies beyond them. */
    int compared = 0;
    for (int e = -12; e < 12; ++e) {
        texsim_lod_out a, b;
        const int64_t mant = (int64_t)3 << 38; /* 0.75 in u0.40 */
        EXPECT(texsim_lod(m, 0, TEXSIM_TEXTURE, mant, e, 0, 0, &a) == TEXSIM_OK);
        EXPECT(texsim_lod(m, 0, TEXSIM_TEXTURE, mant, e + 1, 0, 0, &b) == TEXSIM_OK);
        if ((a.flags | b.flags) & 2 || a.lambda_raw >= 4095 || b.lambda_raw <= -4096) continue;
        EXPECT(b.lambda_raw == a.lambda_raw - 2 * 256);
        ++compared;
    }
    EXPECT(compared >= 8);

    /* Address, bilinear footprint at level 0: u = i + 0.5 texels is texel i's centre, so the
     * footprint starts at i with weight 0 (s = u − 0.5 = i exactly). */
    texsim_lod_out l0 = {0, 0, 1, 0, 0};
    texsim_address_out a;
    EXPECT(texsim_address(m, 0, TEXSIM_TEXTURE, 10 * 256 + 128, 20 * 256 + 128, &l0, &a) ==
           TEXSIM_OK);
    EXPECT(a.fine.level == 0 && a.two_levels == 0);
    EXPECT(a.fine.i[0] == 10 && a.fine.i[1] == 11 && a.fine.j[0] == 20 && a.fine.j[1] == 21);
    EXPECT(a.fine.alpha_raw == 0 && a.fine.beta_raw == 0 && a.fine.border_mask == 0);

    /* What an RTL address stage is loaded with: the 256 × 256 checker, repeat (by a mask: a
     * power of two), trilinear, 9 levels, the mip_pair layout, whose region L is ⌈w_L/8⌉ block
     * rows of ⌈w_L/8⌉ blocks of 320 bytes (docs/stage_address.md): pitches 320·32, 320·16, …,
     * 320 and bases the sums of the regions before, 0 past the last level. */
    texsim_address_constants ac;
    EXPECT(texsim_address_setup(m, 0, TEXSIM_TEXTURE, &ac) == TEXSIM_OK);
    EXPECT(ac.width == 256 && ac.height == 256 && ac.wrap_s == 0 && ac.wrap_t == 0);
    EXPECT(ac.masked_s == 1 && ac.masked_t == 1 && ac.filter == 2 && ac.levels == 9);
    EXPECT(ac.layout == 2 && ac.compressed == 0);
    const uint32_t blocks[9] = {32, 16, 8, 4, 2, 1, 1, 1, 1};
    uint32_t base = 0;
    for (int r = 0; r < 9; ++r) {
        EXPECT(ac.region_base[r] == base && ac.row_pitch[r] == 320 * blocks[r]);
        base += 320 * blocks[r] * blocks[r];
    }
    for (int r = 9; r < TEXSIM_MAX_LEVELS; ++r)
        EXPECT(ac.region_base[r] == 0 && ac.row_pitch[r] == 0);
    EXPECT(texsim_address_setup(m, 0, TEXSIM_SHAPE, &ac) == TEXSIM_BAD_ARGUMENT);
    EXPECT(texsim_address_setup(m, 0, TEXSIM_LINK0, &ac) == TEXSIM_BAD_ARGUMENT);

    /* Fetch, what an RTL filter is loaded with: the scene binds its checker trilinearly. The
     * checker's level 0 (256 texels, 8 squares of 32, scenes/regress/plane_checker.json) is
     * white where ⌊i/32⌋ + ⌊j/32⌋ is even, black elsewhere (docs/scenes.md): the footprint of
     * texel (31, 20)'s centre is i 31, 32 and j 20, 21, so white, black, white, black. */
    texsim_filter_constants fc;
    EXPECT(texsim_filter_setup(m, 0, TEXSIM_TEXTURE, &fc) == TEXSIM_OK);
    EXPECT(fc.filter == TEXSIM_TRILINEAR);
    EXPECT(texsim_filter_setup(m, 0, TEXSIM_SHAPE, &fc) == TEXSIM_BAD_ARGUMENT);
    texsim_address_out edge;
    EXPECT(texsim_address(m, 0, TEXSIM_TEXTURE, 31 * 256 + 128, 20 * 256 + 128, &l0, &edge) ==
           TEXSIM_OK);
    uint8_t quad[4][4];
    EXPECT(texsim_fetch(m, 0, TEXSIM_TEXTURE, &edge.fine, quad) == TEXSIM_OK);
    for (int k = 0; k < 4; ++k)
        for (int c = 0; c < 3; ++c) EXPECT(quad[k][c] == (k % 2 == 0 ? 255 : 0));
    /* The fetch reads at the addresses: one beyond the texture's image is refused. */
    const uint32_t kept = edge.fine.addr[2];
    edge.fine.addr[2] = 0xFFFFFFF0u;
    EXPECT(texsim_fetch(m, 0, TEXSIM_TEXTURE, &edge.fine, quad) == TEXSIM_BAD_ARGUMENT);
    EXPECT(strstr(texsim_last_error(), "texel address") != NULL);
    edge.fine.addr[2] = kept;
    edge.fine.i[1] = 256; /* outside the level */
    EXPECT(texsim_fetch(m, 0, TEXSIM_TEXTURE, &edge.fine, quad) == TEXSIM_BAD_ARGUMENT);
    EXPECT(strstr(texsim_last_error(), "texsim_fetch") != NULL);

    /* Trilinear: four equal texels blend to that texel under any weights; all weights 0 give
     * texel 0 of the fine level. */
    texsim_trilinear_in t;
    memset(&t, 0, sizeof t);
    for (int k = 0; k < 4; ++k)
        for (int c = 0; c < 4; ++c) {
            t.fine[k][c] = (uint8_t)(37 + 50 * c);
            t.coarse[k][c] = (uint8_t)(37 + 50 * c);
        }
    texsim_filter_out f;
    for (int w = 0; w < 256; w += 51) {
        t.f_alpha_raw = t.c_beta_raw = (uint16_t)w;
        t.f_beta_raw = t.c_alpha_raw = t.gamma_raw = (uint16_t)(255 - w);
        EXPECT(texsim_trilinear(m, &t, &f) == TEXSIM_OK);
        for (int c = 0; c < 4; ++c) EXPECT(f.rgba[c] == 37 + 50 * c);
    }
    memset(&t, 0, sizeof t);
    t.fine[0][0] = 200;
    t.fine[1][0] = t.fine[2][0] = t.fine[3][0] = 10;
    EXPECT(texsim_trilinear(m, &t, &f) == TEXSIM_OK);
    EXPECT(f.rgba[0] == 200);
    t.gamma_raw = 256; /* not u0.8 */
    EXPECT(texsim_trilinear(m, &t, &f) == TEXSIM_BAD_ARGUMENT);

    /* Bad arguments name what is wrong. */
    EXPECT(texsim_numerators_at(m, 5, TEXSIM_TEXTURE, 0, 0, &n) == TEXSIM_BAD_ARGUMENT);
    EXPECT(strstr(texsim_last_error(), "object 5") != NULL);
    EXPECT(texsim_numerators_at(m, 0, TEXSIM_SHAPE, 0, 0, &n) == TEXSIM_BAD_ARGUMENT);
    texsim_pixel_out px;
    EXPECT(texsim_pixel(m, info.width, 0, &px) == TEXSIM_BAD_ARGUMENT);
    a.fine.i[0] = -1; /* a border texel without its border bit */
    EXPECT(texsim_filter(m, 0, TEXSIM_TEXTURE, &a, 0, &f) == TEXSIM_BAD_ARGUMENT);
    texsim_model_destroy(m);
}

/* What an RTL stage is loaded with: the knobs, the seed ROM and the plane's rows, checked
 * against their definitions (docs/stage_perspective.md, docs/configuration.md's defaults). */
static void rtl_exports(const char* dir) {
    texsim_model* m = open_model(dir, "scenes/regress/plane_checker.json");
    if (!m) return;
    int64_t k = 0, bits = 0;
    EXPECT(texsim_knob(m, "persp.seed_index_bits", &k) == TEXSIM_OK && k == 7);
    EXPECT(texsim_knob(m, "persp.seed_bits", &bits) == TEXSIM_OK && bits == 10);
    EXPECT(texsim_knob(m, "persp.no_such_knob", &k) == TEXSIM_BAD_ARGUMENT);
    EXPECT(strstr(texsim_last_error(), "persp.no_such_knob") != NULL);

    /* Entry i is 1/midpoint of its interval of Wn, to half an LSB of u1.10. */
    uint64_t seeds[256];
    int32_t count = 0;
    EXPECT(texsim_perspective_seeds(m, seeds, 256, &count) == TEXSIM_OK && count == 128);
    for (int i = 0; i < count && i < 256; ++i) {
        const double mid = 0.5 + (i + 0.5) / 256.0;
        EXPECT(fabs(ldexp((double)seeds[i], -10) - 1.0 / mid) <= ldexp(1.0, -11));
    }
    EXPECT(texsim_perspective_seeds(m, NULL, 0, &count) == TEXSIM_OK && count == 128);

    /* The rows are what the accumulators evaluate, and W = N_w·2^−(exp_w + scale_exp) is the
     * divide's w_mant·2^w_exp exactly (N_w fits Wn's 32 bits at the defaults). */
    texsim_perspective_plane pl;
    EXPECT(texsim_perspective_setup(m, 0, TEXSIM_TEXTURE, &pl) == TEXSIM_OK);
    EXPECT(texsim_perspective_setup(m, 0, TEXSIM_SHAPE, &pl) == TEXSIM_BAD_ARGUMENT);
    EXPECT(texsim_perspective_setup(m, 0, TEXSIM_TEXTURE, &pl) == TEXSIM_OK);
    const int xs[] = {0, 17, 63}, ys[] = {0, 30, 47};
    for (int a = 0; a < 3; ++a) {
        texsim_numerators n;
        texsim_perspective_out p;
        EXPECT(texsim_numerators_at(m, 0, TEXSIM_TEXTURE, xs[a], ys[a], &n) == TEXSIM_OK);
        EXPECT(n.n_u == pl.a[0] * xs[a] + pl.b[0] * ys[a] + pl.c[0]);
        EXPECT(n.n_v == pl.a[1] * xs[a] + pl.b[1] * ys[a] + pl.c[1]);
        EXPECT(n.n_w == pl.a[2] * xs[a] + pl.b[2] * ys[a] + pl.c[2]);
        EXPECT(texsim_perspective(m, 0, TEXSIM_TEXTURE, &n, &p) == TEXSIM_OK);
        if (n.n_w > 0)
            EXPECT(ldexp((double)p.w_mant_raw, p.w_exp - 40) ==
                   ldexp((double)n.n_w, -(pl.exp[2] + pl.scale_exp)));
    }

    /* The LOD's log2 ROM: 2^6 + 1 entries log2(1 + i/64), rounded to u1.12 (the defaults). */
    uint64_t table[128];
    EXPECT(texsim_lod_log2_table(m, table, 128, &count) == TEXSIM_OK && count == 65);
    for (int i = 0; i < count && i < 128; ++i)
        EXPECT(fabs(ldexp((double)table[i], -12) - log2(1.0 + i / 64.0)) <= ldexp(1.0, -13));
    EXPECT(texsim_lod_log2_table(m, NULL, 0, &count) == TEXSIM_OK && count == 65);
    EXPECT(texsim_lod_log2_table(m, NULL, 4, &count) == TEXSIM_BAD_ARGUMENT);
    /* Its constants: the scene's trilinear filter and screen, and λ = K_plane − 2·log2 W + bias
     * where no clamp acts (to the table's error and the s5.8 rounding). */
    texsim_lod_constants lc;
    EXPECT(texsim_lod_setup(m, 0, TEXSIM_SHAPE, &lc) == TEXSIM_BAD_ARGUMENT);
    EXPECT(texsim_lod_setup(m, 0, TEXSIM_TEXTURE, &lc) == TEXSIM_OK);
    EXPECT(lc.trilinear == 1 && lc.width == 64 && lc.height == 48 && lc.levels >= 1);
    int unclamped = 0;
    for (int y = 24; y < 48; y += 3) {
        texsim_numerators n;
        texsim_perspective_out p;
        texsim_lod_out l;
        EXPECT(texsim_numerators_at(m, 0, TEXSIM_TEXTURE, 31, y, &n) == TEXSIM_OK);
        EXPECT(texsim_perspective(m, 0, TEXSIM_TEXTURE, &n, &p) == TEXSIM_OK);
        if (p.w_mant_raw == 0) continue;
        EXPECT(texsim_lod(m, 0, TEXSIM_TEXTURE, p.w_mant_raw, p.w_exp, 31, y, &l) == TEXSIM_OK);
        if (l.flags & 6) continue;
        ++unclamped;
        const double log2_w = log2(ldexp((double)p.w_mant_raw, p.w_exp - 40));
        const double want = ldexp(lc.k_plane_raw, -16) - 2 * log2_w + ldexp(lc.bias_raw, -8);
        EXPECT(fabs(ldexp(l.lambda_raw, -8) - want) <= ldexp(1.0, -9) + 2 * ldexp(1.0, -11));
    }
    EXPECT(unclamped > 0);
    texsim_model_destroy(m);
}

/* A block-compressed texture's address constants and block addresses (docs/stage_blockcodec.md):
 * scenes/plane_bc1.dds is 64 × 64 BC1 (8-byte blocks) with 7 levels, the scene's block grid
 * offset (2, 1). Level L's blocks are ⌈w_L/4⌉² in row-major order, levels one after another:
 * 16², 8², 4², 2², then one block each for 4, 2 and 1 texels. */
static void compressed(const char* dir) {
    texsim_model* m = open_model(dir, "scenes/regress/plane_bc1.json");
    if (!m) return;
    texsim_address_constants ac;
    EXPECT(texsim_address_setup(m, 0, TEXSIM_TEXTURE, &ac) == TEXSIM_OK);
    EXPECT(ac.compressed == 1 && ac.levels == 7 && ac.block_bytes == 8);
    EXPECT(ac.grid_du == 2 && ac.grid_dv == 1);
    const uint32_t blocks[7] = {256, 64, 16, 4, 1, 1, 1};
    uint32_t base = 0;
    for (int l = 0; l < 7; ++l) {
        EXPECT(ac.block_base[l] == base);
        base += 8 * blocks[l];
    }
    for (int l = 7; l < TEXSIM_MAX_LEVELS; ++l) EXPECT(ac.block_base[l] == 0);
    /* Level 0 at the centre of texel (10, 20): the footprint i 10, 11 and j 20, 21. With the
     * grid offset the stored texel is (i − 2, j − 1): blocks (2, 4) and (2, 5) of 16 a row, so
     * byte offsets 8·(4·16 + 2) = 528 (both i) and 8·(5·16 + 2) = 656; the split's block and
     * local are those of i − 2 = 8 and j − 1 = 19 in 8-texel blocks: (1, 0) and (2, 3). */
    texsim_lod_out l0 = {0, 0, 1, 0, 0};
    texsim_address_out a;
    EXPECT(texsim_address(m, 0, TEXSIM_TEXTURE, 10 * 256 + 128, 20 * 256 + 128, &l0, &a) ==
           TEXSIM_OK);
    EXPECT(a.fine.i[0] == 10 && a.fine.j[0] == 20 && a.fine.border_mask == 0);
    EXPECT(a.fine.addr[0] == 528 && a.fine.addr[1] == 528);
    EXPECT(a.fine.addr[2] == 656 && a.fine.addr[3] == 656);
    EXPECT(a.fine.su.block == 1 && a.fine.su.local == 0);
    EXPECT(a.fine.sv.block == 2 && a.fine.sv.local == 3);
    /* Texel (0, 0) stores at (0 − 2 + 64, 0 − 1 + 64) = (62, 63): block (15, 15), byte 8·255. */
    EXPECT(texsim_address(m, 0, TEXSIM_TEXTURE, 128, 128, &l0, &a) == TEXSIM_OK);
    EXPECT(a.fine.i[0] == 0 && a.fine.j[0] == 0 && a.fine.addr[0] == 8 * 255);
    texsim_model_destroy(m);
}

/* A 2D chain's links as lookups of their own: scenes/regress/plane_chain.json's plane modulates
 * its checker by "waves" (scenes/heights.png, 64 × 64, mirrored repeat, the default trilinear)
 * and then by "bands" (a 64 × 64 checker, the default repeat, bilinear). */
static void links(const char* dir) {
    texsim_model* m = open_model(dir, "scenes/regress/plane_chain.json");
    if (!m) return;
    texsim_address_constants ac;
    texsim_filter_constants fc;
    EXPECT(texsim_address_setup(m, 0, TEXSIM_LINK0, &ac) == TEXSIM_OK);
    EXPECT(ac.width == 64 && ac.height == 64 && ac.wrap_s == 1 && ac.wrap_t == 1);
    EXPECT(ac.filter == 2 && ac.levels == 7);
    EXPECT(texsim_filter_setup(m, 0, TEXSIM_LINK1, &fc) == TEXSIM_OK && fc.filter == 1);
    EXPECT(texsim_address_setup(m, 0, TEXSIM_LINK1, &ac) == TEXSIM_OK);
    EXPECT(ac.width == 64 && ac.wrap_s == 0 && ac.wrap_t == 0 && ac.filter == 1);
    /* The main texture is the 256 × 256 checker; the contour bindings do not exist. */
    EXPECT(texsim_address_setup(m, 0, TEXSIM_TEXTURE, &ac) == TEXSIM_OK && ac.width == 256);
    EXPECT(texsim_address_setup(m, 0, TEXSIM_SHAPE, &ac) == TEXSIM_BAD_ARGUMENT);
    texsim_model_destroy(m);
}

/* The contour stage (docs/stage_contour.md) on inputs whose outputs follow by hand from its
 * formulas: d = t − 0.5, n = ⌊−λ⌋, γ' = frac(−λ) (log2_fraction) or 2^frac − 1 (linear),
 * D = d·2^n saturated to s2.16, T = D·(1 + γ') + 0.5 in [0, 1] where λ < 0 (t where λ ≥ 0),
 * t8 = min(255, round(T·256)), colour = outside + round(w·(inside − outside)/256). */
static void contour_stage(const char* dir) {
    char* scene = path_of(dir, "scenes/regress/plane_contour.json");
    char* alt = path_of(dir, "rtl/configs/contour_alt.json");
    texsim_model* m = NULL;
    EXPECT(texsim_model_create(scene, NULL, &m) == TEXSIM_OK);
    if (!m) {
        free(scene);
        free(alt);
        return;
    }
    const uint8_t in[4] = {250, 200, 40, 255}, out[4] = {0, 100, 200, 255};
    texsim_contour_out o;
    /* t = 0.5 is the edge: T = 0.5 for every λ; w = 128 blends halfway (125, 150, 120, 255). */
    EXPECT(texsim_contour(m, 0x8000, -1408, in, out, &o) == TEXSIM_OK);
    EXPECT(o.t_raw == 32768 && o.t8 == 128 && o.delta_raw == 0 && o.magnified == 1);
    EXPECT(o.shift == 5 && o.gamma_raw == 32768 && o.lambda_raw == -1408); /* −λ = 5.5 */
    EXPECT(o.rgba[0] == 125 && o.rgba[1] == 150 && o.rgba[2] == 120 && o.rgba[3] == 255);
    /* λ = 0: an ordinary texture, T = t = 0.25 (the 4 bits below 8 + 4 guard bits dropped);
     * w = 64: 62.5 rounds up to 63, 100 + 25, 200 − 40. */
    EXPECT(texsim_contour(m, 0x400f, 0, in, out, &o) == TEXSIM_OK);
    EXPECT(o.t_raw == 16384 && o.t8 == 64 && o.delta_raw == -16384 && o.magnified == 0);
    EXPECT(o.shift == 0 && o.gamma_raw == 0);
    EXPECT(o.rgba[0] == 63 && o.rgba[1] == 125 && o.rgba[2] == 160 && o.rgba[3] == 255);
    /* λ = −1.5, t = 0.375: n = 1, γ' = 0.5, D = −0.25, T = 0.5 − 0.25 − 0.125 = 0.125. */
    EXPECT(texsim_contour(m, 0x6000, -384, in, out, &o) == TEXSIM_OK);
    EXPECT(o.t_raw == 8192 && o.t8 == 32 && o.delta_raw == -16384 && o.shift == 1);
    EXPECT(o.gamma_raw == 32768);
    /* λ = −16, t one guard LSB (2^−12) above or below 0.5: D = ±2^4 saturates at the s2.16
     * limits and T at 1 (exactly inside, t8 255) or 0 (exactly outside). */
    EXPECT(texsim_contour(m, 0x8010, -4096, in, out, &o) == TEXSIM_OK);
    EXPECT(o.t_raw == 65536 && o.t8 == 255 && o.delta_raw == 131071 && o.shift == 16);
    EXPECT(memcmp(o.rgba, in, 4) == 0);
    EXPECT(texsim_contour(m, 0x7ff0, -4096, in, out, &o) == TEXSIM_OK);
    EXPECT(o.t_raw == 0 && o.t8 == 0 && o.delta_raw == -131072 && memcmp(o.rgba, out, 4) == 0);
    EXPECT(texsim_contour(m, 0x8000, 4096, in, out, &o) == TEXSIM_BAD_ARGUMENT);
    EXPECT(strstr(texsim_last_error(), "4096") != NULL);
    /* The defaults' λ is the LOD's (contour.rule paper, lod.footprint paper: no offset); no
     * linear table. */
    int32_t lambda = 0, count = -1;
    EXPECT(texsim_contour_lambda(m, -300, &lambda) == TEXSIM_OK && lambda == -300);
    EXPECT(texsim_contour_gamma_table(m, NULL, 0, &count) == TEXSIM_OK && count == 0);
    /* The scene's layers: a constant inside colour, a textured outside. */
    texsim_contour_constants c;
    EXPECT(texsim_contour_setup(m, 0, &c) == TEXSIM_OK);
    EXPECT(c.inside_textured == 0 && c.outside_textured == 1);
    EXPECT(c.inside[0] == 250 && c.inside[1] == 200 && c.inside[2] == 40 && c.inside[3] == 255);
    EXPECT(texsim_contour_setup(m, 1, &c) == TEXSIM_BAD_ARGUMENT);
    texsim_model_destroy(m);

    /* contour_alt.json: linear γ', 9 fraction bits, contour.rule footprint (λ one level less,
     * saturated at −16). */
    m = NULL;
    EXPECT(texsim_model_create(scene, alt, &m) == TEXSIM_OK);
    free(scene);
    free(alt);
    if (!m) return;
    uint64_t table[256];
    EXPECT(texsim_contour_gamma_table(m, table, 256, &count) == TEXSIM_OK && count == 256);
    for (int k = 0; k < 256; ++k)
        EXPECT(fabs(ldexp((double)table[k], -16) - (exp2(k / 256.0) - 1)) <= ldexp(1.0, -17));
    EXPECT(texsim_contour_lambda(m, -300, &lambda) == TEXSIM_OK && lambda == -556);
    EXPECT(texsim_contour_lambda(m, -4000, &lambda) == TEXSIM_OK && lambda == -4096);
    /* λ = −1.5, t = 0.375: γ' = √2 − 1, T = 0.5 − 0.25·√2 = 0.14645 → 75/512 in 9 bits. */
    EXPECT(texsim_contour(m, 0x6000, -384, in, out, &o) == TEXSIM_OK);
    EXPECT(o.gamma_raw == (uint16_t)floor(ldexp(sqrt(2.0) - 1, 16) + 0.5));
    EXPECT(o.t_raw == (int32_t)floor(512 * (0.5 - 0.25 * sqrt(2.0)) + 0.5) << 7);
    texsim_model_destroy(m);
}

/* The texel memory (version 6): plane_checker's 256 × 256 checker (8 squares of 32: white where
 * ⌊i/32⌋ + ⌊j/32⌋ is even, docs/scenes.md) in the mip_pair layout (docs/stage_address.md): level
 * 0's texel (i, j) at byte (i>>3)·320 + spread(i&7)·4 + (j>>3)·pitch + spread(j&7)·8, pitch
 * 320 · 32 blocks, spread interleaving a number's bits with zeros; the image is the nine regions
 * 320 · b² bytes (b = 32, 16, 8, 4, 2, 1, 1, 1, 1 blocks a side), one spare word after it. */
static uint32_t spread3(uint32_t x) {
    return (x & 1) | (x & 2) << 1 | (x & 4) << 2;
}
static uint32_t level0_word(uint32_t i, uint32_t j) {
    return ((i >> 3) * 320 + spread3(i & 7) * 4 + (j >> 3) * 320 * 32 + spread3(j & 7) * 8) / 4;
}
static void texel_memory(const char* dir) {
    texsim_model* m = open_model(dir, "scenes/regress/plane_checker.json");
    if (!m) return;
    uint32_t count = 0;
    EXPECT(texsim_texture_words_count(m, 0, TEXSIM_TEXTURE, &count) == TEXSIM_OK);
    EXPECT(count == 320 * (32 * 32 + 16 * 16 + 8 * 8 + 4 * 4 + 2 * 2 + 4) / 4 + 1);
    const uint32_t texels[][2] = {{0, 0},  {1, 0},   {7, 5},  {31, 31},   {32, 0},
                                  {0, 32}, {32, 32}, {63, 1}, {255, 255}, {100, 200}};
    for (size_t n = 0; n < sizeof texels / sizeof texels[0]; ++n) {
        const uint32_t i = texels[n][0], j = texels[n][1];
        uint32_t w = 0x12345678u;
        EXPECT(texsim_texture_words(m, 0, TEXSIM_TEXTURE, level0_word(i, j), 1, &w) == TEXSIM_OK);
        const uint32_t rgb = ((i / 32 + j / 32) % 2 == 0) ? 0xffffffu : 0;
        EXPECT((w & 0xffffffu) == rgb);
    }
    /* A range: words 0 … 5 hold texels (0, 0) (1, 0) (0, 1) (1, 1) (2, 0) (3, 0) (the spread
     * bits), all in the first white square. */
    uint32_t run[6];
    EXPECT(texsim_texture_words(m, 0, TEXSIM_TEXTURE, 0, 6, run) == TEXSIM_OK);
    for (int k = 0; k < 6; ++k) EXPECT((run[k] & 0xffffffu) == 0xffffffu);
    /* The spare word is 0; past it is refused, naming the call. */
    EXPECT(texsim_texture_words(m, 0, TEXSIM_TEXTURE, count - 1, 1, run) == TEXSIM_OK);
    EXPECT(run[0] == 0);
    EXPECT(texsim_texture_words(m, 0, TEXSIM_TEXTURE, count - 1, 2, run) == TEXSIM_BAD_ARGUMENT);
    EXPECT(strstr(texsim_last_error(), "texsim_texture_words") != NULL);
    EXPECT(texsim_texture_words(m, 0, TEXSIM_TEXTURE, 0xffffffffu, 2, run) == TEXSIM_BAD_ARGUMENT);
    EXPECT(texsim_texture_words(m, 0, TEXSIM_SHAPE, 0, 1, run) == TEXSIM_BAD_ARGUMENT);
    EXPECT(texsim_texture_words_count(m, 0, TEXSIM_TEXTURE, NULL) == TEXSIM_BAD_ARGUMENT);
    texsim_model_destroy(m);
    /* A block-compressed texture's memory is its blocks: refused. */
    m = open_model(dir, "scenes/regress/plane_bc1.json");
    if (!m) return;
    EXPECT(texsim_texture_words_count(m, 0, TEXSIM_TEXTURE, &count) == TEXSIM_BAD_ARGUMENT);
    EXPECT(strstr(texsim_last_error(), "block-compressed") != NULL);
    EXPECT(texsim_texture_words(m, 0, TEXSIM_TEXTURE, 0, 1, run) == TEXSIM_BAD_ARGUMENT);
    texsim_model_destroy(m);
}

int main(int argc, char** argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: test_capi SOURCE_DIR\n");
        return 2;
    }
    EXPECT(texsim_api_version() == TEXSIM_API_VERSION);
    errors(argv[1]);
    stages(argv[1]);
    rtl_exports(argv[1]);
    compressed(argv[1]);
    links(argv[1]);
    contour_stage(argv[1]);
    texel_memory(argv[1]);
    if (failures) fprintf(stderr, "%d checks failed\n", failures);
    return failures ? 1 : 0;
}
