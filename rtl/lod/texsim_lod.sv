/* verilator lint_off UNUSEDSIGNAL */ // fields a later rank no longer reads; discarded bits
// The LOD stage of the planar texture unit (docs/stage_lod.md, SPEC §4.2) in synthesizable
// SystemVerilog: from the perspective stage's W = w_mant·2^w_exp and the pixel (x, y),
// log2(w_mant) by a 2^LOG2_TABLE_BITS + 1 entry ROM of log2(1 + i/2^k) and linear
// interpolation, λ = K_plane − 2·log2 W (+ the exact-D term log2(1 + (a²·Xs² + Ys²)/f²) with
// EXACT_DISTANCE), the binding's bias and clamps, one rounding (half up) to LAMBDA_FRAC_BITS,
// and the levels: trilinear fine = clamp(⌊λ⌋), coarse = min(fine + 1, last), γ = frac(λ), or
// Vulkan's nearest level. The model's bits are the specification (src/lod/lod-inl.h);
// rtl/tb/lod_cosim.cpp checks every output bit and every handshake cycle against it.
//
// Timing (sim/timing/stage_timing.cpp): LATENCY = 3 + LOG2_INTERPOLATE·MUL_LATENCY cycles,
// initiation interval 1, as the timing model's stage: the cycle a pixel is accepted takes f
// and the table index from w_mant (the leading-zero count is the perspective stage's), the
// next reads the ROM, the interpolation multiply takes MUL_LATENCY cycles (the product, then
// MUL_LATENCY − 1 registers), and the last cycle's rounding, K − 2·log2 W, bias, clamps and
// selection drive out_* combinationally. The exact-D term is not in the timing model's
// formula: its two products and the leading-zero count of t are in the first cycle here,
// side by side with W's (docs/rtl.md). The handshake is rtl/common/texsim_pipe_control.sv.
//
// The binding's constants (setup_*) are held stable while its pixels are in flight. The ROM
// is read from LOG2_ROM, a $readmemh file the model writes (rtl/tools/rtl_roms.cpp): entry i
// is the model's log2(1 + i/2^k), raw u1.LOG2_FRAC_BITS.
module texsim_lod #(
    parameter int LOG2_TABLE_BITS = 6,   // lod.log2_table_bits (ROM depth 2^k + 1)
    parameter int LOG2_INTERPOLATE = 1,  // lod.log2_interpolate (a multiplier, MUL ranks)
    parameter int LOG2_FRAC_BITS = 12,   // lod.log2_frac_bits (ROM width k + 1)
    parameter int LAMBDA_FRAC_BITS = 8,  // lod.lambda_frac_bits
    parameter int EXACT_DISTANCE = 0,    // lod.distance (0 z, 1 exact)
    parameter int MUL_LATENCY = 3,       // timing.mul_latency
    parameter int XY_BITS = 16,          // pixel index width
    parameter LOG2_ROM = "lod_log2.hex",
    // A planted fault for the co-simulation's own test (docs/rtl.md): ≥ 0 inverts that bit of
    // the ROM entry read for W's mantissa. −1 (the design) plants nothing.
    parameter int PLANT_BIT = -1,
    // A planted handshake fault: 1 leaves the output register out. 0: the design.
    parameter int PLANT_NO_OUTPUT_REGISTER = 0
) (
    input logic clk,
    input logic rst_n,
    // The binding's LOD constants (texsim_lod_setup), raw.
    input logic signed [23:0] setup_k_plane,  // s8.16
    input logic signed [12:0] setup_bias, setup_min_lod, setup_max_lod, // s5.8
    input logic [47:0] setup_inv_focal2, setup_inv_focal2_x, // u8.40: 1/f², a²/f²
    input logic [XY_BITS-1:0] setup_width, setup_height,
    input logic setup_trilinear,          // 0: one level (Vulkan's nearest mip level)
    input logic [3:0] setup_last_level,   // levels − 1
    // Pixels in: W from the perspective stage (w_mant u0.40 in [0.5, 1), 0 behind the eye).
    input logic in_valid,
    output logic in_ready,
    input logic [XY_BITS-1:0] in_x, in_y,
    input logic [39:0] in_w_mant,
    input logic signed [31:0] in_w_exp,
    // LodOut (include/texsim/lod.hpp), raw.
    output logic out_valid,
    input logic out_ready,
    output logic signed [12:0] out_lambda, // s5.8
    output logic [3:0] out_fine, out_coarse,
    output logic [7:0] out_gamma,          // u0.8
    output logic [3:0] out_flags           // 1 magnified, 2 clamped low, 4 clamped high, 8 no W
);
    localparam int K = LOG2_TABLE_BITS;
    localparam int LF = LOG2_FRAC_BITS;
    localparam int RB = 39 - K;                // the interpolation fraction's bits
    localparam int LV = LF + 1;                // a ROM entry, and the slope between two
    localparam int PW = LV + RB;               // slope·fraction
    localparam int LATENCY = 3 + (LOG2_INTERPOLATE != 0 ? MUL_LATENCY : 0);
    localparam int RANKS = LATENCY - 1;
    localparam int LW = 56;                    // λ, 16 fraction bits (the model's int64 holds it)
    localparam int TW = 2 * XY_BITS + 52;      // t = 1 + ((2Xs)²·a²/f² + (2Ys)²/f²)/4, 42 fraction bits

    // --- The ROM: two reads a cycle (W's mantissa and t's) -----------------------------------
    logic [LV-1:0] log2_rom[0:(1 << K)];
    initial $readmemh(LOG2_ROM, log2_rom);

    // --- The ranks: rank c's field f is f[c*W +: W] of a flat vector (slot 0 unused) ---------
    logic [RANKS:1] valid, no_w;
    logic [(RANKS+1)*32-1:0] w_exp;
    logic [(RANKS+1)*8-1:0] t_exp;                // log2 t's integer part (exact-D)
    logic [(RANKS+1)*K-1:0] w_index, t_index;     // the ROM index of each mantissa
    logic [(RANKS+1)*RB-1:0] w_rem, t_rem;        // the bits below it
    logic [(RANKS+1)*LV-1:0] w_low, w_slope, t_low, t_slope; // table[i], table[i+1] − table[i]
    logic [(RANKS+1)*PW-1:0] w_prod, t_prod;      // slope·rem
    logic [RANKS:0] moves;

    localparam logic [LV-1:0] PLANT_MASK =
        PLANT_BIT >= 0 ? LV'(1) << (PLANT_BIT >= 0 ? PLANT_BIT : 0) : '0;
    localparam int MUL_CYCLE = 2;                   // the interpolation multiply's first cycle

    for (genvar c = 0; c < RANKS; c++) begin : cycle
        logic nx_no_w;
        logic [31:0] nx_w_exp;
        logic [7:0] nx_t_exp;
        logic [K-1:0] nx_w_index, nx_t_index;
        logic [RB-1:0] nx_w_rem, nx_t_rem;
        logic [LV-1:0] nx_w_low, nx_w_slope, nx_t_low, nx_t_slope;
        logic [PW-1:0] nx_w_prod, nx_t_prod;
        if (c == 0) begin : mantissas
            // W's mantissa 0.5·(1 + f): f's top K bits index the ROM. Behind the eye (w_mant 0)
            // the model takes 0.5; the outputs are zero there whatever this computes. t's
            // leading one and its top 40 bits (truncated), the same way.
            logic [39:0] mant, t_mant;
            logic signed [XY_BITS+1:0] sx, sy;
            logic [XY_BITS:0] dx, dy;
            logic [TW-1:0] t;
            logic [7:0] t_msb;
            always_comb begin
                nx_no_w = in_w_mant == 0;
                mant = nx_no_w ? 40'h8000000000 : in_w_mant;
                nx_w_exp = in_w_exp;
                nx_w_index = mant[38-:K];
                nx_w_rem = mant[RB-1:0];
                sx = $signed({1'b0, in_x, 1'b1}) - $signed({2'b00, setup_width}); // 2x + 1 − width
                sy = $signed({2'b00, setup_height}) - $signed({1'b0, in_y, 1'b1}); // height − 2y − 1
                dx = (XY_BITS + 1)'(sx < 0 ? -sx : sx);
                dy = (XY_BITS + 1)'(sy < 0 ? -sy : sy);
                t = TW'(dx) * TW'(dx) * TW'(setup_inv_focal2_x) +
                    TW'(dy) * TW'(dy) * TW'(setup_inv_focal2) + (TW'(1) << 42);
                t_msb = '0;
                for (int i = 0; i < TW; i++) if (t[i]) t_msb = 8'(i);
                t_mant = 40'(t >> (t_msb - 39));
                nx_t_exp = EXACT_DISTANCE != 0 ? t_msb - 8'd41 : '0;
                nx_t_index = EXACT_DISTANCE != 0 ? t_mant[38-:K] : '0;
                nx_t_rem = EXACT_DISTANCE != 0 ? t_mant[RB-1:0] : '0;
                nx_w_low = '0;
                nx_w_slope = '0;
                nx_t_low = '0;
                nx_t_slope = '0;
                nx_w_prod = '0;
                nx_t_prod = '0;
            end
        end else if (c == 1) begin : table_read
            // Both ends of the interval: entries i and i + 1 (one read each).
            logic [K:0] wi, ti;
            always_comb begin
                wi = (K + 1)'(w_index[c*K+:K]);
                ti = (K + 1)'(t_index[c*K+:K]);
                nx_no_w = no_w[c];
                nx_w_exp = w_exp[c*32+:32];
                nx_t_exp = t_exp[c*8+:8];
                nx_w_index = w_index[c*K+:K];
                nx_t_index = t_index[c*K+:K];
                nx_w_rem = w_rem[c*RB+:RB];
                nx_t_rem = t_rem[c*RB+:RB];
                nx_w_low = log2_rom[wi] ^ PLANT_MASK;
                nx_w_slope = log2_rom[wi+1] - log2_rom[wi];
                nx_t_low = EXACT_DISTANCE != 0 ? log2_rom[ti] : '0;
                nx_t_slope = EXACT_DISTANCE != 0 ? log2_rom[ti+1] - log2_rom[ti] : '0;
                nx_w_prod = '0;
                nx_t_prod = '0;
            end
        end else begin : pass
            // The interpolation products in the multiply's first cycle; else a register.
            localparam bit MULTIPLY = c == MUL_CYCLE;
            always_comb begin
                nx_no_w = no_w[c];
                nx_w_exp = w_exp[c*32+:32];
                nx_t_exp = t_exp[c*8+:8];
                nx_w_index = w_index[c*K+:K];
                nx_t_index = t_index[c*K+:K];
                nx_w_rem = w_rem[c*RB+:RB];
                nx_t_rem = t_rem[c*RB+:RB];
                nx_w_low = w_low[c*LV+:LV];
                nx_w_slope = w_slope[c*LV+:LV];
                nx_t_low = t_low[c*LV+:LV];
                nx_t_slope = t_slope[c*LV+:LV];
                nx_w_prod = MULTIPLY ? PW'(w_slope[c*LV+:LV]) * PW'(w_rem[c*RB+:RB]) : w_prod[c*PW+:PW];
                nx_t_prod = MULTIPLY ? PW'(t_slope[c*LV+:LV]) * PW'(t_rem[c*RB+:RB]) : t_prod[c*PW+:PW];
            end
        end
        always_ff @(posedge clk)
            if (moves[c]) begin
                no_w[c+1] <= nx_no_w;
                w_exp[(c+1)*32+:32] <= nx_w_exp;
                t_exp[(c+1)*8+:8] <= nx_t_exp;
                w_index[(c+1)*K+:K] <= nx_w_index;
                t_index[(c+1)*K+:K] <= nx_t_index;
                w_rem[(c+1)*RB+:RB] <= nx_w_rem;
                t_rem[(c+1)*RB+:RB] <= nx_t_rem;
                w_low[(c+1)*LV+:LV] <= nx_w_low;
                w_slope[(c+1)*LV+:LV] <= nx_w_slope;
                t_low[(c+1)*LV+:LV] <= nx_t_low;
                t_slope[(c+1)*LV+:LV] <= nx_t_slope;
                w_prod[(c+1)*PW+:PW] <= nx_w_prod;
                t_prod[(c+1)*PW+:PW] <= nx_t_prod;
            end
    end

    // --- Cycle LATENCY − 1: the logs, λ, bias, clamps, rounding and the levels ----------------
    // log2 of a mantissa in [0.5, 1) from its table entry (+ the rounded interpolation): −1 … 0
    // with 16 fraction bits.
    function automatic logic signed [LW-1:0] log2_mantissa(input logic [LV-1:0] low,
                                                           input logic [PW-1:0] prod);
        logic [PW:0] rounded;
        logic signed [LW-1:0] l;
        rounded = ((PW + 1)'(prod) + ((PW + 1)'(1) << (RB - 1))) >> RB;
        l = LW'(low);
        if (LOG2_INTERPOLATE != 0) l = l + LW'(rounded);
        log2_mantissa = (l - (LW'(1) << LF)) <<< (16 - LF);
    endfunction

    localparam int L = RANKS; // the last rank
    localparam int DOWN = 16 - LAMBDA_FRAC_BITS;
    logic signed [LW-1:0] log2_w, lam, lam_biased, lo, hi, lam_clamped, rounded, lr_wide;
    logic signed [13:0] lr, floor_lambda, level, fine, coarse, last;
    logic low, high, past_last, blend;
    logic signed [12:0] last_lambda;
    logic [3:0] last_fine, last_coarse, last_flags;
    logic [7:0] last_gamma;
    always_comb begin
        log2_w = log2_mantissa(w_low[L*LV+:LV], w_prod[L*PW+:PW]) +
                 (LW'($signed(w_exp[L*32+:32])) <<< 16);
        lam = LW'(setup_k_plane) - (log2_w + log2_w);
        if (EXACT_DISTANCE != 0)
            lam = lam + log2_mantissa(t_low[L*LV+:LV], t_prod[L*PW+:PW]) +
                  (LW'($signed({1'b0, t_exp[L*8+:8]})) <<< 16);
        // The binding's bias, then its clamps (min_lod first), one rounding into s5.8.
        lam_biased = lam + (LW'(setup_bias) <<< 8);
        lo = LW'(setup_min_lod) <<< 8;
        hi = LW'(setup_max_lod) <<< 8;
        low = lam_biased < lo;
        high = !low && lam_biased > hi;
        lam_clamped = low ? lo : high ? hi : lam_biased;
        rounded = (lam_clamped + $signed(LW'(1) << (DOWN - 1))) >>> DOWN;
        lr_wide = rounded <<< (8 - LAMBDA_FRAC_BITS);
        lr = lr_wide < -4096 ? -14'sd4096 : lr_wide > 4095 ? 14'sd4095 : 14'(lr_wide);
        last = 14'($signed({1'b0, setup_last_level}));
        if (setup_trilinear) begin
            floor_lambda = lr >>> 8;
            fine = floor_lambda < 0 ? 14'sd0 : floor_lambda > last ? last : floor_lambda;
            coarse = fine + 1 > last ? last : fine + 1;
            blend = lr >= 0 && coarse != fine;
            last_gamma = blend ? lr[7:0] : 8'd0;
            past_last = lr > (last <<< 8);
            level = '0;
        end else begin
            // Vulkan's nearest level ⌈λ + 0.5⌉ − 1 = ⌊(λ·256 + 128 − 1) / 256⌋.
            level = (lr + 14'sd127) >>> 8;
            fine = level < 0 ? 14'sd0 : level > last ? last : level;
            coarse = fine;
            floor_lambda = '0;
            blend = 1'b0;
            last_gamma = 8'd0;
            past_last = level > last;
        end
        last_lambda = no_w[L] ? '0 : lr[12:0];
        last_fine = no_w[L] ? '0 : fine[3:0];
        last_coarse = no_w[L] ? '0 : coarse[3:0];
        if (no_w[L]) last_gamma = '0;
        last_flags = no_w[L] ? 4'b1000 : {1'b0, high || past_last, low, lr < 0};
    end

    // The output register and the handshake (rtl/common/texsim_pipe_control.sv).
    texsim_pipe_control #(
        .RANKS(RANKS),
        .WIDTH(13 + 4 + 4 + 8 + 4),
        .PLANT_NO_OUTPUT_REGISTER(PLANT_NO_OUTPUT_REGISTER)
    ) control (
        .clk, .rst_n, .in_valid, .in_ready, .out_valid, .out_ready, .moves, .valid,
        .last_data({last_lambda, last_fine, last_coarse, last_gamma, last_flags}),
        .out_data({out_lambda, out_fine, out_coarse, out_gamma, out_flags})
    );
endmodule
