// The handshake of a pipelined RTL stage (docs/rtl.md), shared by every stage so that each
// behaves as the timing model's PipeStage (sim/timing/pipe_stage.hpp) with latency
// RANKS + 1 and initiation interval 1: RANKS pipeline ranks plus one output register hold
// RANKS + 1 pixels; rank c's pixel moves up (moves[c]) when rank c + 1 is free or moves, the
// last rank's leaves when the output register is free or leaves (no bubbles). A pixel accepted
// in cycle t (in_valid && in_ready) reaches the last rank in cycle t + RANKS, whose logic
// drives the outputs combinationally, and leaves then (out_valid && out_ready) or later from
// the output register. The stage owns the ranks' data: rank c + 1's registers load when
// moves[c] (moves[0]: the input's pixel is taken). The output register's data is here: the
// stage packs its outputs into one WIDTH-bit bus, last_data (the last rank's logic), and takes
// them from out_data, which is the output register's while it holds a pixel, else last_data.
module texsim_pipe_control #(
    parameter int RANKS = 2,
    parameter int WIDTH = 1,       // the stage's outputs, packed
    // A planted handshake fault (the co-simulation's own test): 1 leaves the output register
    // out (RANKS pixels held, one fewer than the timing model's stage). 0: the design.
    parameter int PLANT_NO_OUTPUT_REGISTER = 0
) (
    input logic clk,
    input logic rst_n,
    input logic in_valid,
    output logic in_ready,
    output logic out_valid,
    input logic out_ready,
    output logic [RANKS:0] moves,  // moves[c]: rank c's pixel leaves it (0: the input's)
    output logic [RANKS:1] valid,  // rank c holds a pixel
    input logic [WIDTH-1:0] last_data,  // the last rank's outputs
    output logic [WIDTH-1:0] out_data   // the stage's outputs
);
    logic skid_valid;  // the output register holds a pixel (it drives out_data)
    logic load_skid;   // the last rank's pixel goes into the output register
    logic [WIDTH-1:0] skid_data;
    localparam int L = RANKS;
    assign out_valid = skid_valid || valid[L];
    always_comb begin
        moves[L] = valid[L] && (PLANT_NO_OUTPUT_REGISTER != 0 ? out_ready : !skid_valid || out_ready);
        for (int c = L - 1; c >= 1; c--) moves[c] = valid[c] && (!valid[c+1] || moves[c+1]);
        in_ready = !valid[1] || moves[1];
        moves[0] = in_valid && in_ready;
        load_skid = PLANT_NO_OUTPUT_REGISTER == 0 && valid[L] && (skid_valid ? out_ready : !out_ready);
    end
    for (genvar c = 0; c < RANKS; c++) begin : rank
        always_ff @(posedge clk)
            if (!rst_n) valid[c+1] <= 1'b0;
            else if (moves[c]) valid[c+1] <= 1'b1;
            else if (moves[c+1]) valid[c+1] <= 1'b0;
    end
    always_ff @(posedge clk)
        if (!rst_n) skid_valid <= 1'b0;
        else if (!skid_valid || out_ready) skid_valid <= load_skid;
    always_ff @(posedge clk)
        if (load_skid) skid_data <= last_data;
    assign out_data = skid_valid ? skid_data : last_data;
endmodule
