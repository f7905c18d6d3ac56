/* verilator lint_off UNUSEDSIGNAL */ // fields a later rank no longer reads; products' discarded bits
// The perspective stage of the planar texture unit (docs/stage_perspective.md, SPEC §4.1) in
// synthesizable SystemVerilog: pixel (x, y) → the row accumulators N_r = a_r·x + b_r·y + c_r,
// W's leading-one normalisation, the reciprocal seed from a ROM, NEWTON_STEPS Newton–Raphson
// steps r ← r·(2 − Wn·r) and u = N_u·r, v = N_v·r rounded half up once to UV_FRAC_BITS and
// saturated to s16.8. The model's bits are the specification; rtl/tb/perspective_cosim.cpp
// checks every output bit and every handshake cycle against it (docs/rtl.md).
//
// Timing (sim/timing/stage_timing.cpp): LATENCY = 2 + (2·NEWTON_STEPS + 1)·MUL_LATENCY cycles,
// initiation interval 1. A pixel accepted in cycle t (in_valid && in_ready) can leave in cycle
// t + LATENCY − 1 (out_valid && out_ready), as the timing model's PipeStage: cycle t computes
// the accumulators, t + 1 normalises W and reads the seed, each multiply takes MUL_LATENCY
// cycles (the product, then MUL_LATENCY − 1 registers: retiming is the synthesis tool's), and
// the last cycle's u, v product and rounding feed out_* combinationally. LATENCY − 1 pipeline
// ranks plus one output register hold LATENCY pixels, and every rank moves up when the next is
// free (no bubbles), so the stage accepts exactly when the timing model's does, under any
// out_ready pattern.
//
// The plane's rows (plane_*) are held stable while its pixels are in flight. The seed ROM is
// read from SEED_ROM, a $readmemh file the model writes (rtl/tools/rtl_roms.cpp): entry i is
// the model's seed for index i, raw u1.SEED_BITS.
module texsim_perspective #(
    parameter int COEF_BITS = 32,       // persp.coef_bits
    parameter int SEED_INDEX_BITS = 7,  // persp.seed_index_bits
    parameter int SEED_BITS = 10,       // persp.seed_bits
    parameter int NEWTON_STEPS = 2,     // persp.newton_steps
    parameter int RECIP_FRAC_BITS = 32, // persp.recip_frac_bits
    parameter int UV_FRAC_BITS = 8,     // persp.uv_frac_bits
    parameter int MUL_LATENCY = 3,      // timing.mul_latency
    parameter int XY_BITS = 16,         // pixel index width
    parameter SEED_ROM = "perspective_seeds.hex",
    // A planted fault for the co-simulation's own test (docs/rtl.md): ≥ 0 inverts that bit of
    // the u accumulator N_u. −1 (the design) plants nothing.
    parameter int PLANT_BIT = -1,
    // A planted handshake fault: 1 leaves the output register out (LATENCY − 1 pixels held,
    // one fewer than the timing model's stage). 0 (the design) plants nothing.
    parameter int PLANT_NO_OUTPUT_REGISTER = 0
) (
    input logic clk,
    input logic rst_n,
    // The plane: rows u, v, w (raw, LSB 2^−exp_r) and the scale W's exponent leaves out.
    input logic signed [COEF_BITS-1:0] plane_a_u, plane_b_u, plane_c_u,
    input logic signed [COEF_BITS-1:0] plane_a_v, plane_b_v, plane_c_v,
    input logic signed [COEF_BITS-1:0] plane_a_w, plane_b_w, plane_c_w,
    input logic signed [15:0] plane_exp_u, plane_exp_v, plane_exp_w, plane_scale_exp,
    // Pixels in.
    input logic in_valid,
    output logic in_ready,
    input logic [XY_BITS-1:0] in_x, in_y,
    // PerspectiveOut (include/texsim/perspective.hpp), raw.
    output logic out_valid,
    input logic out_ready,
    output logic signed [23:0] out_u, out_v, // s16.8
    output logic [39:0] out_w_mant,          // u0.40, 0 behind the eye
    output logic signed [31:0] out_w_exp,
    output logic [41:0] out_recip, // u2.40
    output logic [2:0] out_flags   // 1 behind the eye, 2 u saturated, 4 v saturated
);
    localparam int R = RECIP_FRAC_BITS;
    localparam int LATENCY = 2 + (2 * NEWTON_STEPS + 1) * MUL_LATENCY;
    localparam int RANKS = LATENCY - 1;      // pipeline ranks 1 … RANKS
    localparam int NEWTON_END = 2 + 2 * NEWTON_STEPS * MUL_LATENCY; // first cycle of u, v
    localparam int MSB_BITS = 8;
    localparam int PW = COEF_BITS + R + 2;   // |N|·r
    localparam int QW = PW + 25;             // the rounded quotient, or p·2^24 when k ≤ 0

    // --- The seed ROM -----------------------------------------------------------------------
    logic [SEED_BITS+1:0] seed_rom[0:(1 << SEED_INDEX_BITS) - 1];
    initial $readmemh(SEED_ROM, seed_rom);

    // --- The ranks: rank c holds what cycle c − 1 computed (packed: one vector per field) ------
    // Rank c's field f is f[c*W +: W] of a flat vector (ranks 1 … RANKS; slot 0 unused), the
    // form both Verilator and Yosys read.
    localparam int CB = COEF_BITS, WR = R + 2, WM = MSB_BITS;
    logic [RANKS:1] valid, behind;
    logic [(RANKS+1)*CB-1:0] n_u, n_v, n_w;
    logic [(RANKS+1)*R-1:0] wn;       // Wn, u0.R in [0.5, 1)
    logic [(RANKS+1)*WR-1:0] r, t;    // the reciprocal and Wn·r, u2.R
    logic [(RANKS+1)*WM-1:0] msb;     // W's leading one
    logic [RANKS:0] moves;            // moves[c]: rank c's pixel leaves it (0: the input's)

    // ⌊a·b / 2^R⌋ of the Newton steps.
    function automatic logic [R+1:0] mul_r(input logic [R+1:0] a, input logic [R+1:0] b);
        logic [2*R+3:0] p;
        p = {{(R + 2) {1'b0}}, a} * {{(R + 2) {1'b0}}, b};
        mul_r = p[2*R+1:R];
    endfunction

    localparam int SW = COEF_BITS + XY_BITS + 3;
    localparam logic [CB-1:0] PLANT_MASK =
        PLANT_BIT >= 0 ? CB'(1) << (PLANT_BIT >= 0 ? PLANT_BIT : 0) : '0;
    // One row N = a·x + b·y + c (direct evaluation: the same integers as the model's forward
    // differences, docs/stage_perspective.md).
    function automatic logic [COEF_BITS-1:0] row(input logic signed [COEF_BITS-1:0] a,
                                                 input logic signed [COEF_BITS-1:0] b,
                                                 input logic signed [COEF_BITS-1:0] c,
                                                 input logic [XY_BITS-1:0] x,
                                                 input logic [XY_BITS-1:0] y);
        logic signed [SW-1:0] sum;
        sum = SW'(a) * SW'($signed({1'b0, x})) + SW'(b) * SW'($signed({1'b0, y})) + SW'(c);
        row = sum[COEF_BITS-1:0]; // the model's int64, which it fits (|N| < 2^(COEF_BITS−1))
    endfunction

    for (genvar c = 0; c < RANKS; c++) begin : cycle
        // Rank c + 1 from rank c (cycle 0: from the inputs).
        logic [COEF_BITS-1:0] nx_u, nx_v, nx_w;
        logic [R-1:0] nx_wn;
        logic [R+1:0] nx_r, nx_t;
        logic [MSB_BITS-1:0] nx_msb;
        logic nx_behind;
        if (c == 0) begin : accumulate
            always_comb begin
                nx_u = row(plane_a_u, plane_b_u, plane_c_u, in_x, in_y) ^ PLANT_MASK;
                nx_v = row(plane_a_v, plane_b_v, plane_c_v, in_x, in_y);
                nx_w = row(plane_a_w, plane_b_w, plane_c_w, in_x, in_y);
                nx_wn = '0;
                nx_r = '0;
                nx_t = '0;
                nx_msb = '0;
                nx_behind = 1'b0;
            end
        end else if (c == 1) begin : normalise
            // W = Wn·2^(msb+1), Wn kept with R fraction bits (truncated); the seed indexed by
            // the SEED_INDEX_BITS after the leading one. Behind the eye (W ≤ 0) the model
            // normalises 1; the outputs are zero there whatever this computes.
            logic [COEF_BITS-1:0] w;
            logic [COEF_BITS+R-1:0] scaled;
            logic [R+SEED_INDEX_BITS-1:0] index_bits;
            logic [SEED_BITS+1:0] seed;
            always_comb begin
                nx_u = n_u[(c)*CB +: CB];
                nx_v = n_v[(c)*CB +: CB];
                nx_w = n_w[(c)*CB +: CB];
                nx_t = t[(c)*WR +: WR];
                nx_behind = $signed(n_w[(c)*CB +: CB]) <= 0;
                w = nx_behind ? COEF_BITS'(1) : n_w[(c)*CB +: CB];
                nx_msb = '0;
                for (int i = 0; i < COEF_BITS; i++) if (w[i]) nx_msb = MSB_BITS'(i);
                scaled = {w, {R{1'b0}}} >> (nx_msb + 1);
                nx_wn = scaled[R-1:0];
                index_bits = {nx_wn, {SEED_INDEX_BITS{1'b0}}} >> (R - 1);
                seed = seed_rom[index_bits[SEED_INDEX_BITS-1:0]];
                if (R >= SEED_BITS) nx_r = (R + 2)'(seed) << (R - SEED_BITS);
                else nx_r = (R + 2)'((SEED_BITS + 2)'(seed >> (SEED_BITS - R)));
            end
        end else begin : pass
            // Newton–Raphson, each product truncated to R fraction bits: t = Wn·r in the first
            // cycle of its multiply, r·(2 − t) in the first of the next; else a register.
            localparam bool_t = c < NEWTON_END && (c - 2) % (2 * MUL_LATENCY) == 0;
            localparam bool_r = c < NEWTON_END && (c - 2) % (2 * MUL_LATENCY) == MUL_LATENCY;
            always_comb begin
                nx_u = n_u[(c)*CB +: CB];
                nx_v = n_v[(c)*CB +: CB];
                nx_w = n_w[(c)*CB +: CB];
                nx_wn = wn[(c)*R +: R];
                nx_msb = msb[(c)*WM +: WM];
                nx_behind = behind[c];
                nx_t = bool_t ? mul_r({2'b00, wn[(c)*R +: R]}, r[(c)*WR +: WR]) : t[(c)*WR +: WR];
                nx_r = bool_r ? mul_r(r[(c)*WR +: WR], ((R + 2)'(2) << R) - t[(c)*WR +: WR]) : r[(c)*WR +: WR];
            end
        end
        always_ff @(posedge clk)
            if (moves[c]) begin
                n_u[(c+1)*CB +: CB] <= nx_u;
                n_v[(c+1)*CB +: CB] <= nx_v;
                n_w[(c+1)*CB +: CB] <= nx_w;
                wn[(c+1)*R +: R] <= nx_wn;
                r[(c+1)*WR +: WR] <= nx_r;
                t[(c+1)*WR +: WR] <= nx_t;
                msb[(c+1)*WM +: WM] <= nx_msb;
                behind[c+1] <= nx_behind;
            end
    end
    // --- Cycle LATENCY − 1: u, v, and what leaves -------------------------------------------
    // One texture coordinate, {saturated, s16.8}: |num|·r rounded half up by 2^−k (k of any
    // sign), signed, saturated to s16.8, in the top UV_FRAC_BITS of its 8 fraction bits.
    localparam int UP = 8 - UV_FRAC_BITS;
    localparam logic [QW-1:0] POS_LIMIT = QW'(((1 << 23) - 1) >> UP);
    localparam logic [QW-1:0] NEG_LIMIT = QW'((1 << 23) >> UP);
    function automatic logic [24:0] texcoord(input logic signed [COEF_BITS-1:0] num,
                                             input logic [R+1:0] rr,
                                             input logic signed [31:0] k);
        logic neg, saturated;
        logic [COEF_BITS-1:0] mag;
        logic [PW-1:0] p;
        logic [PW:0] sum;
        logic [QW-1:0] q;
        logic [31:0] kk;
        logic [31:0] c;
        neg = num < 0;
        mag = neg ? COEF_BITS'(-num) : COEF_BITS'(num);
        p = PW'(mag) * PW'(rr);
        if (k >= 1) begin
            // k past PW + 1 rounds to 0 as PW + 1 does (p + 2^(k−1) < 2^k).
            kk = k > PW + 1 ? PW + 1 : k;
            sum = (PW + 1)'(p) + (((PW + 1)'(1) << (kk - 1)) - (PW + 1)'(neg));
            q = QW'(sum) >> kk;
        end else begin
            // p·2^−k exactly; from 2^24 on it saturates whatever the shift.
            kk = -k > 24 ? 24 : -k;
            q = QW'(p) << kk;
        end
        saturated = neg ? q > NEG_LIMIT : q > POS_LIMIT;
        c = neg ? -q[31:0] : q[31:0];
        c = c << UP;
        if (saturated) texcoord = {1'b1, neg ? 24'h800000 : 24'h7fffff};
        else texcoord = {1'b0, c[23:0]};
    endfunction

    localparam int L = RANKS; // the last rank
    logic [24:0] fin_u, fin_v;
    logic signed [31:0] k_common;
    logic [23:0] last_u, last_v;
    logic [39:0] last_w_mant;
    logic [31:0] last_w_exp;
    logic [41:0] last_recip;
    logic [2:0] last_flags;
    always_comb begin
        k_common = 32'(msb[(L)*WM +: WM]) + 32'(R + 1 - UV_FRAC_BITS) - 32'(plane_exp_w);
        fin_u = texcoord(n_u[(L)*CB +: CB], r[(L)*WR +: WR], k_common + 32'(plane_exp_u));
        fin_v = texcoord(n_v[(L)*CB +: CB], r[(L)*WR +: WR], k_common + 32'(plane_exp_v));
        last_u = behind[L] ? '0 : fin_u[23:0];
        last_v = behind[L] ? '0 : fin_v[23:0];
        last_w_mant = behind[L] ? '0 : 40'(wn[(L)*R +: R]) << (40 - R);
        last_recip = behind[L] ? '0 : 42'(r[(L)*WR +: WR]) << (40 - R);
        last_w_exp = behind[L] ? '0 : 32'(msb[(L)*WM +: WM]) + 1 - 32'(plane_exp_w) - 32'(plane_scale_exp);
        last_flags = behind[L] ? 3'b001 : {fin_v[24], fin_u[24], 1'b0};
    end

    // The output register: the LATENCY-th slot, filled when the last rank's pixel cannot leave
    // (the handshake: rtl/common/texsim_pipe_control.sv, shared by the stages).
    texsim_pipe_control #(
        .RANKS(RANKS),
        .WIDTH(24 + 24 + 40 + 32 + 42 + 3),
        .PLANT_NO_OUTPUT_REGISTER(PLANT_NO_OUTPUT_REGISTER)
    ) control (
        .clk, .rst_n, .in_valid, .in_ready, .out_valid, .out_ready, .moves, .valid,
        .last_data({last_u, last_v, last_w_mant, last_w_exp, last_recip, last_flags}),
        .out_data({out_u, out_v, out_w_mant, out_w_exp, out_recip, out_flags})
    );
endmodule
