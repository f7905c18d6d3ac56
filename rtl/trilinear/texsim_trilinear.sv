/* verilator lint_off UNUSEDSIGNAL */ // unread weight bits, the lerps' top bits, rank flags
// The trilinear filter stage of the planar texture unit (docs/stage_trilinear.md, SPEC §4.4) in
// synthesizable SystemVerilog: per channel R, G, B, T the paper's lerps on the fetched texels,
//   F_bottom = t00 + fα·(t10 − t00), F_top = t01 + fα·(t11 − t01)   exact, u8.8
//   F_level  = ⌊F_bottom + fβ·(F_top − F_bottom)⌋_G                   (the coarse level's C_level
//   result   = ⌊F_level + γ·(C_level − F_level)⌋_G                     likewise with cα, cβ)
// with G = GUARD_BITS, then one rounding half up to 8 bits; the binding's filter decides which
// (nearest: texel (i0, j0); bilinear: F_level; trilinear: the γ blend where the address says the
// pixel has two levels, else F_level). The model's bits are the specification
// (src/trilinear/blend-inl.h); rtl/tb/trilinear_cosim.cpp checks every output bit and every
// handshake cycle against it.
//
// Timing (sim/timing/stage_timing.cpp): a bilinear pass takes FILTER_LATENCY cycles; with one
// bilinear unit (BILINEAR_UNITS 1) a pixel with two levels makes two passes through it, one a
// cycle, so it takes FILTER_LATENCY + 1 cycles and the stage accepts the next pixel two cycles
// later (II 2: trilinear at half rate); with two units both levels pass at once (II 1). The
// cycle a pass enters computes its level's bilinear blend (the α and β lerps); the next cycle the
// γ lerp (in the last cycle when FILTER_LATENCY is 2), then registers, and the last cycle's
// rounding drives out_* combinationally. A two-level pixel's fine pass is computed in the cycle
// it is accepted into the pass register, its coarse pass the cycle after, as it enters the
// ranks. The handshake is rtl/common/texsim_pipe_control.sv: FILTER_LATENCY − 1 ranks and the
// output register hold FILTER_LATENCY pixels, the timing model's filter stage's capacity.
//
// Inputs: the texels of the fine and the coarse level in the address stage's order (i0,j0)
// (i1,j0) (i0,j1) (i1,j1), texel k's channel c in bits 32k + 8c; the weights raw u0.8, of which
// only the top SUBTEXEL_BITS (α, β) and GAMMA_BITS (γ) are read: the address and LOD stages
// leave the others 0. The binding's filter (setup_filter) is held stable while its pixels are in
// flight.
module texsim_trilinear #(
    parameter int GUARD_BITS = 4,      // trilinear.guard_bits (0 … 8)
    parameter int SUBTEXEL_BITS = 8,   // address.subtexel_bits: the α, β bits (multiplier width)
    parameter int GAMMA_BITS = 8,      // lod.lambda_frac_bits: the γ bits (multiplier width)
    parameter int FILTER_LATENCY = 4,  // timing.filter_latency (≥ 2 here)
    parameter int BILINEAR_UNITS = 1,  // timing.bilinear_units (1 or 2)
    // A planted fault for the co-simulation's own test (docs/rtl.md): ≥ 0 inverts that bit of
    // the bottom row lerp of channel R (F_bottom, u8.8) in every pass. −1 (the design): none.
    parameter int PLANT_BIT = -1,
    // A planted handshake fault: 1 leaves the output register out. 0: the design.
    parameter int PLANT_NO_OUTPUT_REGISTER = 0
) (
    input logic clk,
    input logic rst_n,
    input logic [1:0] setup_filter,      // 0 nearest, 1 bilinear, 2 trilinear
    input logic in_valid,
    output logic in_ready,
    input logic in_two_levels,           // the address stage's two_levels: a coarse pass
    input logic [127:0] in_fine, in_coarse,
    input logic [7:0] in_f_alpha, in_f_beta, in_c_alpha, in_c_beta, in_gamma, // u0.8
    output logic out_valid,
    input logic out_ready,
    output logic [31:0] out_rgba,        // R in bits 7:0 … T in 31:24, rounded
    output logic [63:0] out_unrounded    // channel c's u8.8 (guard bits) in bits 16c + 15 … 16c
);
    localparam int G = GUARD_BITS;
    localparam int S = SUBTEXEL_BITS;
    localparam int GB = GAMMA_BITS;
    localparam int RANKS = FILTER_LATENCY - 1;
    localparam bit SHARED = BILINEAR_UNITS == 1; // one unit: a two-level pixel passes twice
    // The cycle (rank) whose logic computes the γ lerp: the one after the bilinear passes, or
    // the last when there is no other.
    localparam int GAMMA_RANK = RANKS >= 2 ? 1 : RANKS;
    localparam logic [15:0] PLANT_MASK =
        PLANT_BIT >= 0 ? 16'(1) << (PLANT_BIT >= 0 ? PLANT_BIT : 0) : '0;

    if (FILTER_LATENCY < 2) begin : latency_check
        $error("texsim_trilinear: FILTER_LATENCY %0d: one-cycle filters are not built",
               FILTER_LATENCY);
    end
    if (BILINEAR_UNITS < 1 || BILINEAR_UNITS > 2) begin : units_check
        $error("texsim_trilinear: BILINEAR_UNITS %0d is not 1 or 2", BILINEAR_UNITS);
    end

    // --- The arithmetic (the model's lerps, blend-inl.h) --------------------------------------
    // A row lerp a + w·(b − a) of two 8-bit texels, exact in u8.8: a·2^8 + (b − a)·w, w the
    // weight's top S bits scaled back to u0.8 (|(b − a)·w| < 2^16).
    function automatic logic [15:0] row_lerp(input logic [7:0] a, input logic [7:0] b,
                                             input logic [S-1:0] w);
        logic signed [9:0] d;
        logic signed [S+10:0] p;
        logic signed [18:0] e;
        d = $signed({2'b00, b}) - $signed({2'b00, a});
        p = d * $signed({1'b0, w});
        e = $signed({3'b000, a, 8'h00}) + ($signed(19'(p)) <<< (8 - S));
        row_lerp = e[15:0];
    endfunction
    // a + w·(b − a) of two u8.8 values, computed exactly (16 fraction bits, below 2^24) and
    // floored to G fraction bits in the u8.8 container; w is u0.W in the low W bits.
    function automatic logic [15:0] guard_lerp(input logic [15:0] a, input logic [15:0] b,
                                               input logic [7:0] w, input int W);
        logic signed [16:0] d;
        logic signed [25:0] p;
        logic signed [26:0] e;
        logic [23:0] exact;
        d = $signed({1'b0, b}) - $signed({1'b0, a});
        p = d * $signed({1'b0, w});
        e = $signed({3'b000, a, 8'h00}) + ($signed(27'(p)) <<< (8 - W));
        exact = e[23:0];
        guard_lerp = 16'((exact >> (16 - G)) << (8 - G));
    endfunction
    // One bilinear pass: a level's four texels and its weights → its four channels' F_level.
    function automatic logic [63:0] bilinear(input logic [127:0] q, input logic [S-1:0] alpha,
                                             input logic [S-1:0] beta);
        logic [15:0] bottom, top;
        logic [63:0] r;
        for (int c = 0; c < 4; c++) begin
            bottom = row_lerp(q[8*c+:8], q[32+8*c+:8], alpha);
            if (c == 0) bottom = bottom ^ PLANT_MASK;
            top = row_lerp(q[64+8*c+:8], q[96+8*c+:8], alpha);
            r[16*c+:16] = guard_lerp(bottom, top, 8'(beta), S);
        end
        bilinear = r;
    endfunction

    // --- The passes: cycle 0 of each level ------------------------------------------------------
    // Nearest is the pass with weights 0 (F_level = texel (i0, j0), exactly).
    logic nearest;
    assign nearest = setup_filter == 2'd0;
    logic [S-1:0] f_alpha, f_beta, c_alpha, c_beta;
    logic [GB-1:0] gamma;
    assign f_alpha = nearest ? '0 : in_f_alpha[7-:S];
    assign f_beta = nearest ? '0 : in_f_beta[7-:S];
    assign c_alpha = in_c_alpha[7-:S];
    assign c_beta = in_c_beta[7-:S];
    assign gamma = in_gamma[7-:GB];

    // The ranks (texsim_pipe_control): rank c's fields are f[(c−1)*W +: W] of a flat vector:
    // F_level and C_level (from the γ rank on, the result in fine), γ, and whether the
    // γ lerp is still to do.
    logic [RANKS:0] moves;
    logic [RANKS:1] valid;
    logic ctl_in_valid, ctl_in_ready;
    logic [RANKS*64-1:0] fine_level, coarse_level;
    logic [RANKS*GB-1:0] gamma_rank;
    logic [RANKS:1] blend;
    // What enters rank 1 when moves[0].
    logic [63:0] enter_fine, enter_coarse;
    logic [GB-1:0] enter_gamma;
    logic enter_blend;
    logic trilinear;
    assign trilinear = setup_filter == 2'd2;

    if (SHARED) begin : one_unit
        // The pass register: a two-level pixel accepted in the cycle before, its fine level's
        // F_level done, its coarse pass this cycle through the same unit.
        logic second;
        logic [63:0] second_fine;
        logic [127:0] second_quad;
        logic [S-1:0] second_alpha, second_beta;
        logic [GB-1:0] second_gamma;
        logic [63:0] unit_out;
        logic accept;
        always_comb begin
            unit_out = bilinear(second ? second_quad : in_fine, second ? second_alpha : f_alpha,
                                second ? second_beta : f_beta);
            in_ready = ctl_in_ready && !second;
            accept = in_valid && in_ready;
            // A one-level pixel enters the ranks at once; a two-level one from the register.
            ctl_in_valid = second || (in_valid && !in_two_levels);
            enter_fine = second ? second_fine : unit_out;
            enter_coarse = second ? unit_out : '0;
            enter_gamma = second ? second_gamma : '0;
            enter_blend = second && trilinear;
        end
        always_ff @(posedge clk)
            if (!rst_n) second <= 1'b0;
            else if (accept && in_two_levels) second <= 1'b1;
            else if (moves[0]) second <= 1'b0;
        always_ff @(posedge clk)
            if (accept && in_two_levels) begin
                second_fine <= unit_out;
                second_quad <= in_coarse;
                second_alpha <= c_alpha;
                second_beta <= c_beta;
                second_gamma <= gamma;
            end
    end else begin : two_units
        always_comb begin
            in_ready = ctl_in_ready;
            ctl_in_valid = in_valid;
            enter_fine = bilinear(in_fine, f_alpha, f_beta);
            enter_coarse = in_two_levels ? bilinear(in_coarse, c_alpha, c_beta) : '0;
            enter_gamma = in_two_levels ? gamma : '0;
            enter_blend = in_two_levels && trilinear;
        end
    end

    // --- The ranks: the γ lerp in GAMMA_RANK's cycle, else registers --------------------------
    for (genvar c = 0; c < RANKS; c++) begin : rank
        // Rank c's pixel (c = 0: the one entering), and what rank c + 1 loads from it.
        logic [63:0] fine, coarse, nx_fine;
        logic [GB-1:0] g;
        logic b;
        if (c == 0) begin : entering
            assign fine = enter_fine;
            assign coarse = enter_coarse;
            assign g = enter_gamma;
            assign b = enter_blend;
        end else begin : held
            assign fine = fine_level[(c-1)*64+:64];
            assign coarse = coarse_level[(c-1)*64+:64];
            assign g = gamma_rank[(c-1)*GB+:GB];
            assign b = blend[c];
        end
        always_comb
            for (int k = 0; k < 4; k++)
                nx_fine[16*k+:16] = c == GAMMA_RANK && b
                                        ? guard_lerp(fine[16*k+:16], coarse[16*k+:16], 8'(g), GB)
                                        : fine[16*k+:16];
        always_ff @(posedge clk)
            if (moves[c]) begin
                fine_level[c*64+:64] <= nx_fine;
                coarse_level[c*64+:64] <= c == GAMMA_RANK ? '0 : coarse;
                gamma_rank[c*GB+:GB] <= c == GAMMA_RANK ? '0 : g;
                blend[c+1] <= c == GAMMA_RANK ? 1'b0 : b;
            end
    end

    // --- The last cycle: the γ lerp if not done, the rounding ----------------------------------
    localparam int L = RANKS;
    logic [63:0] last_unrounded;
    logic [31:0] last_rgba;
    always_comb begin
        for (int k = 0; k < 4; k++) begin
            last_unrounded[16*k+:16] =
                GAMMA_RANK == L && blend[L] ? guard_lerp(fine_level[(L-1)*64+16*k+:16],
                                                         coarse_level[(L-1)*64+16*k+:16],
                                                         8'(gamma_rank[(L-1)*GB+:GB]), GB)
                                            : fine_level[(L-1)*64+16*k+:16];
            // Half up: (x + 2^7) >> 8 (at most 255: x ≤ 255·2^8).
            last_rgba[8*k+:8] = 8'((17'(last_unrounded[16*k+:16]) + 17'd128) >> 8);
        end
    end

    // The output register and the handshake (rtl/common/texsim_pipe_control.sv).
    texsim_pipe_control #(
        .RANKS(RANKS),
        .WIDTH(64 + 32),
        .PLANT_NO_OUTPUT_REGISTER(PLANT_NO_OUTPUT_REGISTER)
    ) control (
        .clk, .rst_n, .in_valid(ctl_in_valid), .in_ready(ctl_in_ready), .out_valid, .out_ready,
        .moves, .valid, .last_data({last_unrounded, last_rgba}),
        .out_data({out_unrounded, out_rgba})
    );
endmodule
