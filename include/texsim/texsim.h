/* texsim's C API: the bit-exact texture unit of a scene, stage by stage, for a testbench in C
 * or SystemVerilog (DPI-C: every function takes and returns plain C types and structs).
 *
 * A model is made from a scene file (and optionally a configuration file that replaces the
 * scene's hardware knobs); its planar stages are then called one at a time with a stage's
 * inputs, as the model's own units are (the same code: docs/architecture.md), or the whole pixel
 * at once. Fixed-point values travel as their raw integers: a field `x_raw` of format sI.F or
 * uI.F holds value · 2^F (docs/pipeline.md lists every format).
 *
 * Errors: every function returns a texsim_status; on an error, texsim_last_error() gives the
 * message (naming the file, JSON key and value of bad input), valid on the calling thread until
 * its next call. A model is immutable once made: calls on one model from several threads are
 * safe.
 *
 * Versioned: TEXSIM_API_VERSION changes whenever a struct or a signature below changes;
 * texsim_api_version() gives the library's, to be compared with the header's. */
#ifndef TEXSIM_TEXSIM_H
#define TEXSIM_TEXSIM_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define TEXSIM_API_VERSION 6

typedef enum texsim_status {
    TEXSIM_OK = 0,
    TEXSIM_BAD_INPUT = 2,    /* a scene or configuration file refused (as the CLI's exit 2) */
    TEXSIM_BAD_ARGUMENT = 3, /* a null pointer, an object or binding the scene lacks */
    TEXSIM_INTERNAL = 4      /* anything else (the message says what) */
} texsim_status;

typedef struct texsim_model texsim_model;

/* Which of an object's texture lookups a stage call is for. */
typedef enum texsim_binding {
    TEXSIM_TEXTURE = 0, /* the object's texture */
    TEXSIM_SHAPE = 1,   /* a contour's shape, inside and outside textures */
    TEXSIM_INSIDE = 2,
    TEXSIM_OUTSIDE = 3,
    TEXSIM_LINK0 = 4, /* a 2D chain's links (the texture's "modulate", docs/scenes.md), in order */
    TEXSIM_LINK1 = 5
} texsim_binding;

int texsim_api_version(void);
const char* texsim_last_error(void);

/* scene_path: a scene JSON (docs/scenes.md); config_path: NULL, or a configuration JSON whose
 * knobs replace the scene's (docs/configuration.md). *out is NULL after an error. */
texsim_status texsim_model_create(const char* scene_path, const char* config_path,
                                  texsim_model** out);
void texsim_model_destroy(texsim_model* model);

/* The value of hardware knob `name` ("persp.newton_steps", docs/configuration.md; a knob with
 * named choices gives its index), as the model was made with. */
texsim_status texsim_knob(const texsim_model* model, const char* name, int64_t* out);

/* The frame's size and the scene's objects. */
typedef struct texsim_scene_info {
    int32_t width, height;
    int32_t objects;
} texsim_scene_info;
texsim_status texsim_scene(const texsim_model* model, texsim_scene_info* out);
/* What object `object` is: a plane (the stage calls take it), and its lookups. A plane with a
 * contour whose stage is on takes its colour from the contour stage, not its texture. */
typedef struct texsim_object_info {
    uint8_t plane, textured, contour;
} texsim_object_info;
texsim_status texsim_object(const texsim_model* model, int32_t object, texsim_object_info* out);

/* Perspective: the row accumulators of a lookup at pixel (x, y), and their divide. */
typedef struct texsim_numerators {
    int64_t n_u, n_v, n_w;
} texsim_numerators;
typedef struct texsim_perspective_out {
    int32_t u_raw, v_raw; /* s16.8 level-0 texels */
    int64_t w_mant_raw;   /* W = w_mant · 2^w_exp, w_mant u0.40 in [0.5, 1), 0 behind the eye */
    int32_t w_exp;
    int64_t recip_raw; /* u2.40, ≈ 1/w_mant (docs/stage_perspective.md) */
    uint8_t flags;     /* 1 behind the eye, 2 u saturated, 4 v saturated */
} texsim_perspective_out;
texsim_status texsim_numerators_at(const texsim_model* model, int32_t object,
                                   texsim_binding binding, int32_t x, int32_t y,
                                   texsim_numerators* out);
texsim_status texsim_perspective(const texsim_model* model, int32_t object, texsim_binding binding,
                                 const texsim_numerators* in, texsim_perspective_out* out);

/* What an RTL perspective stage is loaded with (rtl/, docs/rtl.md): the plane's rows
 * N_r = a[r]·x + b[r]·y + c[r] (rows u, v, w; raw, LSB 2^−exp[r]) and its scale (W's exponent
 * leaves it out), as the model's setup made them for this lookup. */
typedef struct texsim_perspective_plane {
    int64_t a[3], b[3], c[3];
    int32_t exp[3];
    int32_t scale_exp;
} texsim_perspective_plane;
texsim_status texsim_perspective_setup(const texsim_model* model, int32_t object,
                                       texsim_binding binding, texsim_perspective_plane* out);
/* The perspective unit's reciprocal seed table, the ROM an RTL divide reads: entry i raw
 * u1.persp.seed_bits (docs/stage_perspective.md). Writes min(capacity, 2^seed_index_bits)
 * entries to out and the table's size to *count. */
texsim_status texsim_perspective_seeds(const texsim_model* model, uint64_t* out, int32_t capacity,
                                       int32_t* count);

/* LOD: from the perspective stage's W and the pixel. */
typedef struct texsim_lod_out {
    int32_t lambda_raw; /* s5.8 levels, after bias and clamps */
    uint8_t fine, coarse;
    uint16_t gamma_raw; /* u0.8 weight of the coarse level */
    uint8_t flags;
} texsim_lod_out;
texsim_status texsim_lod(const texsim_model* model, int32_t object, texsim_binding binding,
                         int64_t w_mant_raw, int32_t w_exp, int32_t x, int32_t y,
                         texsim_lod_out* out);

/* What an RTL LOD stage is loaded with (rtl/, docs/rtl.md): the lookup's LOD constants, as the
 * model's setup made them (docs/stage_lod.md). */
typedef struct texsim_lod_constants {
    int32_t k_plane_raw;                        /* s8.16, lod.log2_frac_bits used */
    int32_t bias_raw, min_lod_raw, max_lod_raw; /* s5.8 */
    uint64_t inv_focal2_raw, inv_focal2_x_raw;  /* u8.40: 1/f² and a²/f² (lod.distance exact) */
    int32_t width, height;                      /* the screen, for the pixel's Xs, Ys */
    uint8_t trilinear;                          /* 1: two levels; 0: Vulkan's nearest level */
    uint8_t levels;                             /* the texture's mip levels, 1 … 15 */
} texsim_lod_constants;
texsim_status texsim_lod_setup(const texsim_model* model, int32_t object, texsim_binding binding,
                               texsim_lod_constants* out);
/* The LOD unit's log2 table, the ROM an RTL LOD reads: entry i = log2(1 + i/2^k) raw
 * u1.lod.log2_frac_bits, k = lod.log2_table_bits. Writes min(capacity, 2^k + 1) entries to out
 * and the table's size to *count. */
texsim_status texsim_lod_log2_table(const texsim_model* model, uint64_t* out, int32_t capacity,
                                    int32_t* count);

/* Address: per level, the footprint, the paper's four-number split and the texel addresses in
 * address.layout. */
typedef struct texsim_coord_split {
    int32_t block;
    uint8_t local;
    uint16_t weight_raw; /* u0.8 */
    uint32_t drop;
} texsim_coord_split;
typedef struct texsim_level_address {
    uint8_t level;
    int32_t i[2], j[2]; /* wrapped texel indices; −1 = border */
    uint16_t alpha_raw, beta_raw;
    texsim_coord_split su, sv;
    uint32_t addr[4]; /* (i0,j0) (i1,j0) (i0,j1) (i1,j1) */
    uint8_t border_mask;
} texsim_level_address;
typedef struct texsim_address_out {
    texsim_level_address fine, coarse;
    uint8_t two_levels;
} texsim_address_out;
texsim_status texsim_address(const texsim_model* model, int32_t object, texsim_binding binding,
                             int32_t u_raw, int32_t v_raw, const texsim_lod_out* lod,
                             texsim_address_out* out);

/* What an RTL address stage is loaded with (rtl/, docs/rtl.md): the lookup's address
 * constants, as the model's setup made them (AddressUnit::constants, docs/stage_address.md). */
#define TEXSIM_MAX_LEVELS 15
typedef struct texsim_address_constants {
    int32_t width, height;  /* level 0's size; level L's is max(1, size >> L) */
    uint8_t wrap_s, wrap_t; /* 0 repeat, 1 mirrored repeat, 2 clamp to edge, 3 clamp to border */
    uint8_t masked_s, masked_t; /* 1: the axis repeats a power-of-two size (wrapped by a mask) */
    uint8_t filter;             /* 0 nearest, 1 bilinear, 2 trilinear */
    uint8_t levels;             /* the texture's mip levels, 1 … 15 */
    uint8_t layout;             /* address.layout: 0 row_major, 1 tiled, 2 mip_pair */
    uint8_t compressed;         /* 1: a block-compressed chain, addressed by its blocks */
    /* Per region R (a level; mip_pair: level R's fine blocks and level R+1's coarse parents):
     * its first byte in the texture's image and its row pitch in bytes; 0 past the last level. */
    uint32_t region_base[TEXSIM_MAX_LEVELS], row_pitch[TEXSIM_MAX_LEVELS];
    /* A compressed chain (0 otherwise): the bytes of one 4 × 4 block (8 BC1, 16 BC3), level 0's
     * block-grid offset (du, dv), 0 … 3 each (level L's is du >> L), and per level its first
     * block's byte offset in the block data (levels one after another, blocks row-major). */
    uint8_t block_bytes, grid_du, grid_dv;
    uint32_t block_base[TEXSIM_MAX_LEVELS];
} texsim_address_constants;
texsim_status texsim_address_setup(const texsim_model* model, int32_t object,
                                   texsim_binding binding, texsim_address_constants* out);

/* Fetch and filter: the binding's texels where the address names them, blended by its filter
 * (nearest, bilinear or trilinear, as the scene binds it). */
typedef struct texsim_filter_out {
    uint8_t rgba[4];
    uint16_t unrounded_raw[4]; /* u8.8, before the final rounding (a contour's shape T: [3]) */
} texsim_filter_out;
texsim_status texsim_filter(const texsim_model* model, int32_t object, texsim_binding binding,
                            const texsim_address_out* address, uint16_t gamma_raw,
                            texsim_filter_out* out);

/* The trilinear stage alone on given texels (fine and coarse quads in the order of addr[]) and
 * u0.8 weights. */
typedef struct texsim_trilinear_in {
    uint8_t fine[4][4], coarse[4][4];
    uint16_t f_alpha_raw, f_beta_raw, c_alpha_raw, c_beta_raw, gamma_raw;
} texsim_trilinear_in;
texsim_status texsim_trilinear(const texsim_model* model, const texsim_trilinear_in* in,
                               texsim_filter_out* out);

/* What an RTL trilinear stage is loaded with (rtl/, docs/rtl.md): the binding's filter, as the
 * model bound it (the mode decides the blend; a pixel's two_levels, from the address, whether
 * its coarse level is fetched and blended), and its border colour. */
typedef enum texsim_filter_mode {
    TEXSIM_NEAREST = 0,  /* texel (i0, j0) of the fine level */
    TEXSIM_BILINEAR = 1, /* the fine level's four texels */
    TEXSIM_TRILINEAR = 2 /* both levels, blended by γ where the address says two_levels */
} texsim_filter_mode;
typedef struct texsim_filter_constants {
    uint8_t filter;    /* a texsim_filter_mode */
    uint8_t border[4]; /* RGBT where a level's border_mask bit is set */
} texsim_filter_constants;
texsim_status texsim_filter_setup(const texsim_model* model, int32_t object, texsim_binding binding,
                                  texsim_filter_constants* out);
/* Fetch: the four texels of one level that an address names (texsim_address's fine or coarse),
 * in the order of addr[], the border colour where border_mask says: the trilinear stage's input
 * quad, as the model's filter reads it (a compressed level's texels through the block decoder).
 * out[k][c] is texel k's channel c (RGBT). */
texsim_status texsim_fetch(const texsim_model* model, int32_t object, texsim_binding binding,
                           const texsim_level_address* level, uint8_t out[4][4]);

/* The whole pixel (x, y): the visible object (−1: background) and its final colour. */
typedef struct texsim_pixel_out {
    int32_t object;
    uint8_t rgba[4];
} texsim_pixel_out;
texsim_status texsim_pixel(const texsim_model* model, int32_t x, int32_t y, texsim_pixel_out* out);

/* DPI-C forms: the same calls with only the types SystemVerilog's DPI-C passes directly
 * (chandle, string, int; outputs by pointer), for a scoreboard such as
 * rtl/tb/tb_scoreboard.sv. A colour is one int, R in the low byte: R | G<<8 | B<<16 | T<<24.
 * An empty config string means none. */
void* texsim_dpi_create(const char* scene_path, const char* config_path); /* NULL on error */
void texsim_dpi_destroy(void* model);
const char* texsim_dpi_last_error(void);
int texsim_dpi_frame(void* model, int* width, int* height);
int texsim_dpi_object(void* model, int object, int* plane, int* textured, int* contour);
int texsim_dpi_pixel(void* model, int x, int y, int* object, int* rgba);
/* The texture of plane `object` at (x, y) through the stage calls one by one (numerators,
 * perspective, LOD, address, filter): its colour. */
int texsim_dpi_texture_stages(void* model, int object, int x, int y, int* rgba);

/* --- Contour (API version 6) ----------------------------------------------------------------
 * The contour stage (docs/stage_contour.md), ContourUnit::compute on the caller's inputs: t the
 * shape's blended T with its guard bits (texsim_filter's unrounded_raw[3] of the shape lookup,
 * Blend raw u8.8), lambda the stage's λ (s5.8, from the shape's LOD by texsim_contour_lambda),
 * inside and outside the layers' colours (RGBT). */
typedef struct texsim_contour_out {
    int32_t t_raw;      /* T, u1.16, 0 … 1 (contour.frac_bits used) */
    uint8_t t8;         /* min(255, round(T·256)) */
    uint8_t rgba[4];    /* outside + T·(inside − outside) */
    int32_t lambda_raw; /* the stage's λ input, s5.8 */
    int32_t delta_raw;  /* D = (t − 0.5) << n, s2.16, saturated; t − 0.5 where λ ≥ 0 */
    uint8_t shift;      /* n = ⌊−λ⌋, 0 … 16 (0 where λ ≥ 0) */
    uint16_t gamma_raw; /* γ' (contour.gamma), u0.16 (0 where λ ≥ 0) */
    uint8_t magnified;  /* λ < 0: the shift-add ran */
} texsim_contour_out;
texsim_status texsim_contour(const texsim_model* model, uint16_t t_raw, int32_t lambda_raw,
                             const uint8_t inside[4], const uint8_t outside[4],
                             texsim_contour_out* out);
/* The stage's λ from the shape lookup's LOD λ (texsim_lod's lambda_raw): less
 * contour_input_offset (contour.rule, lod.footprint), saturated to s5.8, as the pipeline forms
 * it. */
texsim_status texsim_contour_lambda(const texsim_model* model, int32_t lod_lambda_raw,
                                    int32_t* out);
/* What a contour plane's layers are: textured (their colour is texsim_filter's rgba of the
 * TEXSIM_INSIDE / TEXSIM_OUTSIDE lookup) or constant colours. */
typedef struct texsim_contour_constants {
    uint8_t inside_textured, outside_textured;
    uint8_t inside[4], outside[4]; /* the constant colours (where not textured) */
} texsim_contour_constants;
texsim_status texsim_contour_setup(const texsim_model* model, int32_t object,
                                   texsim_contour_constants* out);
/* The contour unit's linear γ' table, the ROM an RTL contour stage reads with contour.gamma =
 * linear: entry k = 2^(k/256) − 1 raw u0.16. Writes min(capacity, 256) entries to out and the
 * table's size to *count (0 for log2_fraction: no table). */
texsim_status texsim_contour_gamma_table(const texsim_model* model, uint64_t* out, int32_t capacity,
                                         int32_t* count);

/* --- The texel memory (version 6; rtl/chain/texsim_addr_filter.sv, docs/rtl.md) ---------------
 * The binding's texture image as the model's fetch reads it (TextureImage::words, the layout
 * address.layout): 32-bit words at word addresses (a texel's byte address / 4), each a texel
 * packed R in the low byte, R | G<<8 | B<<16 | T<<24; slots that hold no texel are 0. What a
 * testbench serves a memory port from. A block-compressed texture is refused
 * (TEXSIM_BAD_ARGUMENT): its memory is its blocks, not texel words. */
/* The image's size in words (image_bytes / 4, and one spare word after it). */
texsim_status texsim_texture_words_count(const texsim_model* model, int32_t object,
                                         texsim_binding binding, uint32_t* count);
/* Words first … first + count − 1 into out[0 … count − 1]; a range past the image is refused. */
texsim_status texsim_texture_words(const texsim_model* model, int32_t object,
                                   texsim_binding binding, uint32_t first, uint32_t count,
                                   uint32_t* out);

#ifdef __cplusplus
}
#endif

#endif /* TEXSIM_TEXSIM_H */
