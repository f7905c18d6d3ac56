/* verilator lint_off UNUSEDSIGNAL */ // the address outputs the filter does not read (i, j, …)
/* verilator lint_off UNUSEDPARAM */
// The address stage chained through a texel memory port into the trilinear filter stage
// (docs/rtl.md "The address → memory → filter chain"), as the timing model has them
// (sim/timing/timing_model.cpp):
//
//   texsim_address → FIFO (timing.fifo_depth) → tag: the memory request → fragment FIFO
//   (timing.fragment_fifo) → read: the memory response → FIFO (timing.fifo_depth) →
//   texsim_trilinear
//
// The memory port is where the timing model's texel cache and memory sit (TagCheck, TexelCache,
// MemoryModel): whatever serves it (the co-simulation's harness, from the model's texture image
// and its cache model; or an architect's own memory model) decides when a pixel's tag check is
// done and when its texels are there.
//   - Request (mem_req_*): valid/ready. mem_req_valid from the cycle the tag stage takes the
//     pixel from its FIFO (it does so when it holds none and the fragment FIFO has room, at the
//     start of the cycle) until the memory accepts it (mem_req_ready: the cycle its tag check
//     is done). mem_req_word[32k +: 32] is texel k's word address (its byte address / 4; k 0 … 3
//     the fine level's (i0,j0) (i1,j0) (i0,j1) (i1,j1), 4 … 7 the coarse level's), mem_req_fetch
//     bit k whether texel k is read (not a border texel; the coarse ones only where the address
//     says two_levels). Held stable while valid.
//   - Response (mem_rsp_*): valid/ready, in request order: mem_rsp_valid from the cycle the
//     oldest unread request's texels are usable (at the earliest the cycle after its request was
//     accepted), mem_rsp_data[32k +: 32] texel k's word (packed R in the low byte; anything where
//     mem_rsp_fetch said 0), held until mem_rsp_ready takes it: the read stage takes the
//     fragment FIFO's head with its texels, as the timing model's read stage takes the fragment
//     FIFO's head once its texels have arrived.
// The read stage reads the pixel's texels out of the cache's data array in max(1, ⌈lines /
// CACHE_PORTS⌉) cycles (its latency and initiation interval, the timing model's TexelRead),
// lines the distinct LINE_BYTES lines of the texels it reads; it puts the border colour
// (setup_border) in place of the border texels and forms the filter's two quads.
//
// γ, which the address stage does not carry, travels beside it in a FIFO pushed when the stage
// accepts a pixel and popped when it hands one on (the stage is in order, at most
// ADDRESS_LATENCY pixels inside). The constants (setup_*) are held stable while a lookup's
// pixels are in flight.
module texsim_addr_filter #(
    parameter int SUBTEXEL_BITS = 8,    // address.subtexel_bits
    parameter int LAYOUT = 2,           // address.layout
    parameter int ADDRESS_LATENCY = 2,  // timing.address_latency
    parameter int GUARD_BITS = 4,       // trilinear.guard_bits
    parameter int GAMMA_BITS = 8,       // lod.lambda_frac_bits
    parameter int FILTER_LATENCY = 4,   // timing.filter_latency
    parameter int BILINEAR_UNITS = 1,   // timing.bilinear_units
    parameter int FIFO_DEPTH = 4,       // timing.fifo_depth
    parameter int FRAGMENT_FIFO = 256,  // timing.fragment_fifo
    parameter int LINE_BYTES = 64,      // cache.line_bytes
    parameter int CACHE_PORTS = 4,      // cache.ports
    // A planted fault in the memory path (docs/rtl.md): ≥ 0 inverts that bit of the fine
    // level's texel 0's word address at the request port. −1 (the design): none.
    parameter int PLANT_BIT = -1,
    // A planted handshake fault: 1 leaves the trilinear stage's output register out.
    parameter int PLANT_NO_OUTPUT_REGISTER = 0
) (
    input logic clk,
    input logic rst_n,
    // The address stage's constants (texsim_address_setup) and the binding's filter and border
    // colour (texsim_filter_setup; R in bits 7:0).
    input logic [15:0] setup_width, setup_height,
    input logic [1:0] setup_wrap_s, setup_wrap_t,
    input logic setup_masked_s, setup_masked_t,
    input logic [1:0] setup_filter,
    input logic [3:0] setup_last_level,
    input logic [15*32-1:0] setup_region_base, setup_row_pitch,
    input logic [31:0] setup_border,
    // Pixels in: the address stage's input (u, v, the LOD's levels and γ).
    input logic in_valid,
    output logic in_ready,
    input logic signed [23:0] in_u, in_v,
    input logic [3:0] in_fine, in_coarse,
    input logic [7:0] in_gamma,
    // The texel memory port.
    output logic mem_req_valid,
    input logic mem_req_ready,
    output logic [8*32-1:0] mem_req_word,
    output logic [7:0] mem_req_fetch,
    input logic mem_rsp_valid,
    output logic mem_rsp_ready,
    input logic [8*32-1:0] mem_rsp_data,
    // Pixels out: the trilinear stage's output.
    output logic out_valid,
    input logic out_ready,
    output logic [31:0] out_rgba,
    output logic [63:0] out_unrounded
);
    localparam logic [31:0] PLANT_MASK =
        PLANT_BIT >= 0 ? 32'(1) << (PLANT_BIT >= 0 ? PLANT_BIT : 0) : '0;

    // --- The address stage, and γ beside it ---------------------------------------------------
    logic a_valid, a_ready;
    logic [3:0] a_f_level, a_c_level;
    logic signed [15:0] a_f_i0, a_f_i1, a_f_j0, a_f_j1, a_c_i0, a_c_i1, a_c_j0, a_c_j1;
    logic [7:0] a_f_alpha, a_f_beta, a_c_alpha, a_c_beta;
    logic signed [15:0] a_f_block_u, a_f_block_v, a_c_block_u, a_c_block_v;
    logic [2:0] a_f_local_u, a_f_local_v, a_c_local_u, a_c_local_v;
    logic [21:0] a_f_drop_u, a_f_drop_v, a_c_drop_u, a_c_drop_v;
    logic [31:0] a_f_addr0, a_f_addr1, a_f_addr2, a_f_addr3;
    logic [31:0] a_c_addr0, a_c_addr1, a_c_addr2, a_c_addr3;
    logic [3:0] a_f_border, a_c_border;
    logic a_two_levels;
    texsim_address #(
        .SUBTEXEL_BITS(SUBTEXEL_BITS), .LAYOUT(LAYOUT), .ADDRESS_LATENCY(ADDRESS_LATENCY)
    ) address (
        .clk, .rst_n, .setup_width, .setup_height, .setup_wrap_s, .setup_wrap_t, .setup_masked_s,
        .setup_masked_t, .setup_filter, .setup_last_level, .setup_region_base, .setup_row_pitch,
        // Uncompressed textures only: the read stage takes texel words and has no block
        // decoder (a compressed texture's memory holds its blocks).
        .setup_compressed(1'b0), .setup_grid_du(2'd0), .setup_grid_dv(2'd0),
        .setup_block16(1'b0), .setup_block_base('0),
        .in_valid, .in_ready, .in_u, .in_v, .in_fine, .in_coarse, .in_gamma,
        .out_valid(a_valid), .out_ready(a_ready),
        .out_f_level(a_f_level), .out_c_level(a_c_level),
        .out_f_i0(a_f_i0), .out_f_i1(a_f_i1), .out_f_j0(a_f_j0), .out_f_j1(a_f_j1),
        .out_c_i0(a_c_i0), .out_c_i1(a_c_i1), .out_c_j0(a_c_j0), .out_c_j1(a_c_j1),
        .out_f_alpha(a_f_alpha), .out_f_beta(a_f_beta), .out_c_alpha(a_c_alpha),
        .out_c_beta(a_c_beta), .out_f_block_u(a_f_block_u), .out_f_block_v(a_f_block_v),
        .out_c_block_u(a_c_block_u), .out_c_block_v(a_c_block_v),
        .out_f_local_u(a_f_local_u), .out_f_local_v(a_f_local_v),
        .out_c_local_u(a_c_local_u), .out_c_local_v(a_c_local_v),
        .out_f_drop_u(a_f_drop_u), .out_f_drop_v(a_f_drop_v), .out_c_drop_u(a_c_drop_u),
        .out_c_drop_v(a_c_drop_v), .out_f_addr0(a_f_addr0), .out_f_addr1(a_f_addr1),
        .out_f_addr2(a_f_addr2), .out_f_addr3(a_f_addr3), .out_c_addr0(a_c_addr0),
        .out_c_addr1(a_c_addr1), .out_c_addr2(a_c_addr2), .out_c_addr3(a_c_addr3),
        .out_f_border(a_f_border), .out_c_border(a_c_border), .out_two_levels(a_two_levels)
    );
    // γ of the pixels inside the address stage (ADDRESS_LATENCY at most, + 1: a slot frees
    // only the cycle after its pop, and a pixel may enter in the cycle one leaves).
    logic g_ready_unused, g_valid_unused;
    logic [7:0] a_gamma;
    texsim_fifo #(
        .DEPTH(ADDRESS_LATENCY + 1),
        .WIDTH(8)
    ) gamma_fifo (
        .clk, .rst_n, .in_valid(in_valid && in_ready), .in_ready(g_ready_unused),
        .in_data(in_gamma), .out_valid(g_valid_unused), .out_ready(a_valid && a_ready),
        .out_data(a_gamma)
    );

    // --- FIFO → the tag stage: the memory request ----------------------------------------------
    // What the FIFO carries: the eight texel addresses, the border masks, the weights,
    // two_levels and γ.
    localparam int QW = 8 * 32 + 8 + 32 + 1 + 8;
    logic q_valid, q_ready;
    logic [QW-1:0] q_data;
    texsim_fifo #(
        .DEPTH(FIFO_DEPTH),
        .WIDTH(QW)
    ) address_fifo (
        .clk, .rst_n, .in_valid(a_valid), .in_ready(a_ready),
        .in_data({a_c_addr3, a_c_addr2, a_c_addr1, a_c_addr0, a_f_addr3, a_f_addr2, a_f_addr1,
                  a_f_addr0, a_c_border, a_f_border, a_c_beta, a_c_alpha, a_f_beta, a_f_alpha,
                  a_two_levels, a_gamma}),
        .out_valid(q_valid), .out_ready(q_ready), .out_data(q_data)
    );
    // The pixel being checked: taken from the FIFO when none is held and the fragment FIFO had
    // room at the start of the cycle (the timing model's TagCheck), held until the memory
    // accepts its request.
    logic t_held;
    logic [QW-1:0] t_hold;
    logic frag_room;
    assign q_ready = !t_held && frag_room;
    wire t_take = q_valid && q_ready;
    wire [QW-1:0] t_cur = t_held ? t_hold : q_data;
    assign mem_req_valid = t_held || t_take;
    wire req_fire = mem_req_valid && mem_req_ready;
    always_ff @(posedge clk)
        if (!rst_n) t_held <= 1'b0;
        else if (req_fire) t_held <= 1'b0;
        else if (t_take) t_held <= 1'b1;
    always_ff @(posedge clk)
        if (t_take) t_hold <= q_data;
    // The request: the byte addresses / 4, and which texels are read.
    wire [3:0] t_f_border = t_cur[41+:4];
    wire [3:0] t_c_border = t_cur[45+:4];
    wire t_two_levels = t_cur[8];
    always_comb begin
        for (int k = 0; k < 8; k++) mem_req_word[32*k+:32] = {2'b00, t_cur[49+32*k+2+:30]};
        mem_req_word[0+:32] = mem_req_word[0+:32] ^ PLANT_MASK;
        mem_req_fetch = {t_two_levels ? ~t_c_border : 4'b0000, ~t_f_border};
    end
    // The distinct cache lines of the texels read (the read stage's cycles): texel k's line is
    // new when no earlier texel read is in it (TextureMemory: the fine texels, then the coarse).
    logic [3:0] t_lines, t_read_cycles;
    always_comb begin
        logic [31:0] line[8];
        logic seen;
        t_lines = '0;
        for (int k = 0; k < 8; k++) begin
            line[k] = mem_req_word[32*k+:32] / 32'(LINE_BYTES / 4);
            seen = 1'b0;
            for (int j = 0; j < k; j++)
                if (mem_req_fetch[j] && line[j] == line[k]) seen = 1'b1;
            if (mem_req_fetch[k] && !seen) t_lines = t_lines + 1'b1;
        end
        t_read_cycles = t_lines == 0 ? 4'd1 : 4'((32'(t_lines) + CACHE_PORTS - 1) / CACHE_PORTS);
    end

    // --- The fragment FIFO: the pixels whose requests are in the memory, in order ------------
    // It carries what the read stage and the filter need besides the texels.
    localparam int FW = 4 + 8 + 41;
    logic f_valid, f_ready;
    logic [FW-1:0] f_data;
    texsim_fifo #(
        .DEPTH(FRAGMENT_FIFO),
        .WIDTH(FW)
    ) fragment_fifo (
        .clk, .rst_n, .in_valid(req_fire), .in_ready(frag_room),
        .in_data({t_read_cycles, t_c_border, t_f_border, t_cur[0+:41]}),
        .out_valid(f_valid), .out_ready(f_ready), .out_data(f_data)
    );

    // --- The read stage: the head's texels, in its read cycles -----------------------------------
    wire [3:0] f_cycles = f_data[49+:4];
    wire [3:0] f_c_border = f_data[45+:4];
    wire [3:0] f_f_border = f_data[41+:4];
    wire f_two_levels = f_data[8];
    // The filter's input: the quads (border texels in the border colour; no coarse quad for
    // a one-level pixel), the weights, two_levels and γ.
    localparam int RW = 2 * 128 + 32 + 1 + 8;
    logic [RW-1:0] r_new, r_hold;
    always_comb begin
        logic [127:0] fine, coarse;
        for (int k = 0; k < 4; k++) begin
            fine[32*k+:32] = f_f_border[k] ? setup_border : mem_rsp_data[32*k+:32];
            coarse[32*k+:32] = !f_two_levels ? 32'd0
                               : f_c_border[k] ? setup_border : mem_rsp_data[128+32*k+:32];
        end
        r_new = {coarse, fine, f_data[0+:41]};
    end
    logic r_held;
    logic [3:0] r_wait;   // cycles until the held pixel may leave
    logic [3:0] r_ii;     // cycles until the stage may take the next
    logic o_ready;
    wire r_eligible = r_held && r_wait == 0;
    wire r_leaves = r_eligible && o_ready;
    assign mem_rsp_ready = f_valid && (!r_held || r_leaves) && r_ii == 0;
    wire r_accept = mem_rsp_ready && mem_rsp_valid;
    assign f_ready = r_accept;
    // A one-cycle read leaves in the cycle it is taken, unless the output FIFO is full.
    wire r_pass = !r_held && r_accept && f_cycles == 4'd1;
    always_ff @(posedge clk)
        if (!rst_n) begin
            r_held <= 1'b0;
            r_wait <= '0;
            r_ii <= '0;
        end else begin
            if (r_accept) r_ii <= f_cycles - 1'b1;
            else if (r_ii != 0) r_ii <= r_ii - 1'b1;
            if (r_accept && !(r_pass && o_ready)) begin
                r_held <= 1'b1;
                r_wait <= f_cycles >= 4'd2 ? f_cycles - 4'd2 : 4'd0;
            end else if (r_leaves) begin
                r_held <= 1'b0;
            end else if (r_held && r_wait != 0) begin
                r_wait <= r_wait - 1'b1;
            end
        end
    always_ff @(posedge clk)
        if (r_accept) r_hold <= r_new;

    // --- FIFO → the trilinear stage ----------------------------------------------------------------
    logic b_valid, b_ready;
    logic [RW-1:0] b_data;
    texsim_fifo #(
        .DEPTH(FIFO_DEPTH),
        .WIDTH(RW)
    ) read_fifo (
        .clk, .rst_n, .in_valid(r_eligible || r_pass), .in_ready(o_ready),
        .in_data(r_held ? r_hold : r_new), .out_valid(b_valid), .out_ready(b_ready),
        .out_data(b_data)
    );
    texsim_trilinear #(
        .GUARD_BITS(GUARD_BITS), .SUBTEXEL_BITS(SUBTEXEL_BITS), .GAMMA_BITS(GAMMA_BITS),
        .FILTER_LATENCY(FILTER_LATENCY), .BILINEAR_UNITS(BILINEAR_UNITS),
        .PLANT_NO_OUTPUT_REGISTER(PLANT_NO_OUTPUT_REGISTER)
    ) filter (
        .clk, .rst_n, .setup_filter, .in_valid(b_valid), .in_ready(b_ready),
        .in_two_levels(b_data[8]), .in_fine(b_data[41+:128]), .in_coarse(b_data[169+:128]),
        .in_f_alpha(b_data[9+:8]), .in_f_beta(b_data[17+:8]), .in_c_alpha(b_data[25+:8]),
        .in_c_beta(b_data[33+:8]), .in_gamma(b_data[0+:8]), .out_valid, .out_ready, .out_rgba,
        .out_unrounded
    );
endmodule
