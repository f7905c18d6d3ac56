/* verilator lint_off UNUSEDSIGNAL */ // rank fields a later rank no longer reads; top bits
// The contour stage of the planar texture unit (docs/stage_contour.md, SPEC §4.5) in
// synthesizable SystemVerilog: the shift-add sharpening of the shape's blended T by the stage's
// λ = log2 Ps and the double-layer blend,
//   d = t − 0.5 (rounded half up to FRAC_BITS), n = ⌊−λ⌋, f = frac(−λ),
//   D = d << n saturated to s2.16, γ' = f (GAMMA_READING 0, log2_fraction) or ROM[f] = 2^f − 1
//   (GAMMA_READING 1, linear), T = D + γ'·D + 0.5 exact, rounded half up once to FRAC_BITS and
//   saturated to [0, 1]                                                         where λ < 0,
//   T = t rounded to FRAC_BITS                                                  where λ ≥ 0,
//   w = round(T·256) (u1.8), T8 = min(255, w),
//   colour = outside + round_half_up(w·(inside − outside)/256) per channel.
// The model's bits are the specification (src/contour/contour-inl.h); rtl/tb/contour_cosim.cpp
// checks every output bit and every handshake cycle against it.
//
// Timing (sim/timing/stage_timing.cpp): latency MUL_LATENCY + 1, initiation interval 1, as the
// timing model's contour stage: the cycle a pixel is accepted forms d, n, f, reads γ' and
// shifts (D); the γ'·D multiply takes MUL_LATENCY cycles (the product, then MUL_LATENCY − 1
// registers), and its last cycle's add, rounding, saturation, weight and layer blend drive
// out_* combinationally. The handshake is rtl/common/texsim_pipe_control.sv.
//
// Inputs: t the shape's blended T with guard bits (the trilinear stage's out_unrounded T, Blend
// raw u8.8, of which the top 8 + GUARD_BITS bits are read); λ the stage's (s5.8, the LOD's less
// contour_input_offset); the layers' colours, R in bits 7:0 … T in 31:24. The ROM (linear γ')
// is read from GAMMA_ROM, a $readmemh file the model writes (rtl/tools/rtl_roms.cpp): entry k is
// the model's 2^(k/256) − 1, raw u0.16.
module texsim_contour #(
    parameter int FRAC_BITS = 12,     // contour.frac_bits (1 … 16): the roundings of d and T
    parameter int GUARD_BITS = 4,     // trilinear.guard_bits (0 … 8): t's bits read
    parameter int GAMMA_READING = 0,  // contour.gamma (0 log2_fraction, 1 linear: the ROM)
    parameter int MUL_LATENCY = 3,    // timing.mul_latency (≥ 1)
    parameter GAMMA_ROM = "contour_gamma.hex",
    // A planted fault for the co-simulation's own test (docs/rtl.md): ≥ 0 inverts that bit of
    // D (the barrel shifter's output, s2.16) as rank 1 takes it. −1 (the design): none.
    parameter int PLANT_BIT = -1,
    // A planted handshake fault: 1 leaves the output register out. 0: the design.
    parameter int PLANT_NO_OUTPUT_REGISTER = 0
) (
    input logic clk,
    input logic rst_n,
    input logic in_valid,
    output logic in_ready,
    input logic [15:0] in_t,               // Blend raw u8.8
    input logic signed [12:0] in_lambda,   // s5.8
    input logic [31:0] in_inside, in_outside,
    // ContourOut (include/texsim/contour.hpp), raw.
    output logic out_valid,
    input logic out_ready,
    output logic [16:0] out_t,             // T, u1.16
    output logic [7:0] out_t8,
    output logic [31:0] out_rgba,          // R in bits 7:0 … T in 31:24
    output logic signed [12:0] out_lambda, // the λ input
    output logic signed [17:0] out_delta,  // D, s2.16 (d where λ ≥ 0)
    output logic [4:0] out_shift,          // n (0 where λ ≥ 0)
    output logic [15:0] out_gamma,         // γ', u0.16 (0 where λ ≥ 0)
    output logic out_magnified             // λ < 0
);
    localparam int F = FRAC_BITS;
    localparam int G = GUARD_BITS;
    localparam int KD = 16 - F;            // the bits d and a λ ≥ 0 T drop (u0.16, s2.16)
    localparam int KS = 32 - F;            // the bits the sum drops (s4.32)
    localparam int RANKS = MUL_LATENCY;    // latency MUL_LATENCY + 1
    localparam logic [17:0] PLANT_MASK =
        PLANT_BIT >= 0 ? 18'(1) << (PLANT_BIT >= 0 ? PLANT_BIT : 0) : '0;

    if (MUL_LATENCY < 1) begin : latency_check
        $error("texsim_contour: MUL_LATENCY %0d is below 1", MUL_LATENCY);
    end
    if (FRAC_BITS < 1 || FRAC_BITS > 16 || GUARD_BITS < 0 || GUARD_BITS > 8) begin : width_check
        $error("texsim_contour: FRAC_BITS %0d or GUARD_BITS %0d out of range", FRAC_BITS,
               GUARD_BITS);
    end

    // --- Cycle 0: d, n, f, γ', D ---------------------------------------------------------------
    // t/256 as u0.16 is Blend's raw bits; its 8 + G meaningful ones.
    logic [15:0] tf;
    assign tf = in_t & ~16'((1 << (8 - G)) - 1);
    // d = t − 0.5 exact in s2.16, rounded half up to F bits: −0.5 … +0.5.
    logic signed [17:0] d;
    always_comb begin
        logic signed [18:0] dx;
        dx = $signed({3'b000, tf}) - 19'sd32768;
        if (KD > 0) dx = ((dx + (19'sd1 <<< (KD > 0 ? KD - 1 : 0))) >>> KD) <<< KD;
        d = 18'(dx);
    end
    // λ ≥ 0: T = t rounded to F bits, at most 1.
    logic [16:0] plain;
    always_comb begin
        logic [17:0] r;
        r = {2'b00, tf};
        if (KD > 0) r = ((r + (18'd1 << (KD > 0 ? KD - 1 : 0))) >> KD) << KD;
        plain = r > 18'd65536 ? 17'd65536 : 17'(r);
    end
    // −λ where λ < 0 (1/256 … 16): n its integer part, f its fraction.
    logic magnified;
    logic [12:0] neg;
    logic [4:0] n;
    logic [7:0] f;
    assign magnified = in_lambda < 0;
    assign neg = magnified ? 13'(-in_lambda) : 13'd0;
    assign n = 5'(neg[12:8]);
    assign f = neg[7:0];
    // γ': f itself, or the linear mantissa 2^f − 1 from the model's table.
    logic [15:0] g;
    if (GAMMA_READING != 0) begin : linear
        logic [15:0] gamma_rom[0:255];
        initial $readmemh(GAMMA_ROM, gamma_rom);
        assign g = gamma_rom[f];
    end else begin : log2_fraction
        assign g = {f, 8'h00};
    end
    // D = d << n, saturated to s2.16 (|d·2^n| < 2^31: the shift cannot wrap).
    logic signed [17:0] shifted;
    always_comb begin
        logic signed [34:0] wide;
        wide = 35'(d) <<< n;
        if (wide > 35'sd131071) shifted = 18'sd131071;
        else if (wide < -35'sd131072) shifted = -18'sd131072;
        else shifted = 18'(wide);
        shifted = shifted ^ PLANT_MASK;
    end
    // What the ranks carry of D, n, γ': the outputs' values (d, 0, 0 where λ ≥ 0), D and γ'
    // also the multiply's operands (its product is not read where λ ≥ 0).
    logic signed [17:0] delta;
    assign delta = magnified ? shifted : d;

    // --- The ranks: rank c's fields f[(c−1)*W +: W] of flat vectors -----------------------------
    logic [RANKS:0] moves;
    logic [RANKS:1] valid;
    logic [RANKS:1] r_mag;
    logic [RANKS*13-1:0] r_lambda;
    logic [RANKS*17-1:0] r_plain;
    logic [RANKS*18-1:0] r_delta;
    logic [RANKS*5-1:0] r_n;
    logic [RANKS*16-1:0] r_g;
    logic [RANKS*32-1:0] r_inside, r_outside;
    logic [RANKS*35-1:0] r_product;         // γ'·D, s2.32 (from rank 2 on)

    always_ff @(posedge clk)
        if (moves[0]) begin
            r_mag[1] <= magnified;
            r_lambda[0+:13] <= in_lambda;
            r_plain[0+:17] <= plain;
            r_delta[0+:18] <= delta;
            r_n[0+:5] <= magnified ? n : 5'd0;
            r_g[0+:16] <= magnified ? g : 16'd0;
            r_inside[0+:32] <= in_inside;
            r_outside[0+:32] <= in_outside;
            r_product[0+:35] <= '0; // rank 1's product is formed from its D, γ' (product1)
        end
    // γ'·D, computed from rank 1's D and γ' (its cycle is the multiply's first).
    logic signed [34:0] product1;
    assign product1 = $signed(r_delta[0+:18]) * $signed({1'b0, r_g[0+:16]});
    for (genvar c = 1; c < RANKS; c++) begin : rank
        always_ff @(posedge clk)
            if (moves[c]) begin
                r_mag[c+1] <= r_mag[c];
                r_lambda[c*13+:13] <= r_lambda[(c-1)*13+:13];
                r_plain[c*17+:17] <= r_plain[(c-1)*17+:17];
                r_delta[c*18+:18] <= r_delta[(c-1)*18+:18];
                r_n[c*5+:5] <= r_n[(c-1)*5+:5];
                r_g[c*16+:16] <= r_g[(c-1)*16+:16];
                r_inside[c*32+:32] <= r_inside[(c-1)*32+:32];
                r_outside[c*32+:32] <= r_outside[(c-1)*32+:32];
                r_product[c*35+:35] <= c == 1 ? product1 : r_product[(c-1)*35+:35];
            end
    end

    // --- The last cycle: the add, rounding, saturation, weight and layer blend -----------------
    localparam int L = RANKS;
    logic l_mag;
    logic signed [17:0] l_delta;
    logic [16:0] last_t;
    logic [7:0] last_t8;
    logic [31:0] last_rgba;
    logic signed [12:0] last_lambda;
    logic signed [17:0] last_delta;
    logic [4:0] last_shift;
    logic [15:0] last_gamma;
    always_comb begin
        logic signed [34:0] product;
        logic signed [39:0] sum, rounded;
        logic [16:0] sharp;
        logic [9:0] w;
        logic [7:0] a, b;
        logic signed [9:0] diff;
        logic signed [20:0] step_x;
        logic signed [12:0] step;
        logic signed [13:0] chan;
        l_mag = r_mag[L];
        l_delta = $signed(r_delta[(L-1)*18+:18]);
        product = L == 1 ? product1 : $signed(r_product[(L-1)*35+:35]);
        // D + γ'·D + 0.5, exact in s4.32; rounded half up to F bits, then to u1.16.
        sum = (40'(l_delta) <<< 16) + 40'(product) + (40'sd1 <<< 31);
        rounded = (sum + (40'sd1 <<< (KS - 1))) >>> KS;       // T in units of 2^−F
        rounded = rounded <<< (16 - F);                      // u1.16
        if (rounded < 0) sharp = 17'd0;
        else if (rounded > 40'sd65536) sharp = 17'd65536;
        else sharp = 17'(rounded);
        last_t = l_mag ? sharp : r_plain[(L-1)*17+:17];
        last_delta = l_delta;
        last_shift = r_n[(L-1)*5+:5];
        last_gamma = r_g[(L-1)*16+:16];
        last_lambda = $signed(r_lambda[(L-1)*13+:13]);
        // w = round(T·256): 0 … 256 (T ≤ 1).
        w = 10'((18'(last_t) + 18'd128) >> 8);
        last_t8 = w > 10'd255 ? 8'd255 : 8'(w);
        for (int c = 0; c < 4; c++) begin
            a = r_outside[(L-1)*32+8*c+:8];
            b = r_inside[(L-1)*32+8*c+:8];
            diff = $signed({2'b00, b}) - $signed({2'b00, a});
            step_x = $signed({1'b0, w}) * diff;             // |·| ≤ 256·255
            step = 13'((step_x + 21'sd128) >>> 8);           // −255 … +255: no bound acts
            chan = $signed({6'b000000, a}) + 14'(step);
            last_rgba[8*c+:8] = chan < 0 ? 8'd0 : chan > 14'sd255 ? 8'd255 : 8'(chan);
        end
    end

    // The output register and the handshake (rtl/common/texsim_pipe_control.sv).
    localparam int OW = 17 + 8 + 32 + 13 + 18 + 5 + 16 + 1;
    texsim_pipe_control #(
        .RANKS(RANKS),
        .WIDTH(OW),
        .PLANT_NO_OUTPUT_REGISTER(PLANT_NO_OUTPUT_REGISTER)
    ) control (
        .clk, .rst_n, .in_valid, .in_ready, .out_valid, .out_ready, .moves, .valid,
        .last_data({last_t, last_t8, last_rgba, last_lambda, last_delta, last_shift, last_gamma,
                    l_mag}),
        .out_data({out_t, out_t8, out_rgba, out_lambda, out_delta, out_shift, out_gamma,
                   out_magnified})
    );
endmodule
