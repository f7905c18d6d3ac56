#!/usr/bin/env bash
# A frame traced whole and as N row bands (`texsim trace --band K/N`, docs/regression.md
# "Sharding"): the bands' traces concatenated in order equal the one-process trace byte for
# byte, --timing records included. Both are streamed through sha1sum, never stored (a 3840×2160
# plane_checker trace with --timing is 5.5 GB of text).
#   tests/shard_trace.sh TEXSIM SCENE WxH N
set -euo pipefail
texsim=$1 scene=$2 resolution=$3 bands=$4
opts=(trace "$scene" --resolution "$resolution" --timing --quiet -o /dev/stdout)

whole=$("$texsim" "${opts[@]}" 2> /dev/null | sha1sum)
joined=$(for ((k = 0; k < bands; k++)); do
    "$texsim" "${opts[@]}" --band "$k/$bands" 2> /dev/null || exit 1
done | sha1sum)
echo "whole  $whole"
echo "joined $joined ($bands bands)"
[ "$whole" = "$joined" ]
