#!/bin/sh
# Renders docs/modes.jpg, the README's tour of the display modes: real `relief shot`
# frames at 900x600, shrunk to 300x200 and labelled (needs ImageMagick's montage).
# Run from the repo root: sh docs/make-modes.sh
set -eu
relief=${RELIEF:-target/release/relief}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
shot() { name=$1; shift; "$relief" shot -o "$tmp/$name.png" "$@"; }
shot 1-default
shot 2-wireframe --keys g
shot 3-function --set function=sombrero --set camera_phi=55
shot 4-normals --keys n
shot 5-texture --keys "e e e e e" --set camera_phi=45 --set z_scale=4
shot 6-colour --keys "c c c c c c c c c" --set camera_phi=45
shot 7-directional --keys p
shot 8-clipped --set z_scale=5
shot 9-anaglyph --keys s
shot 10-double --keys "s s"
montage -font DejaVu-Sans -pointsize 14 -background '#f4f4f4' -geometry 300x200+4+4 -tile 5x \
    -label 'default (function 1)' "$tmp/1-default.png" \
    -label 'g: wireframe' "$tmp/2-wireframe.png" \
    -label 'f: sombrero, phi 55°' "$tmp/3-function.png" \
    -label 'n: normals as colour' "$tmp/4-normals.png" \
    -label 'e: rock, height + colour' "$tmp/5-texture.png" \
    -label 'c: colour texture' "$tmp/6-colour.png" \
    -label 'p: directional lights' "$tmp/7-directional.png" \
    -label 'facteurZ 5: clipped at |z| = 2' "$tmp/8-clipped.png" \
    -label 's: anaglyph' "$tmp/9-anaglyph.png" \
    -label 's s: double (side by side)' "$tmp/10-double.png" \
    -quality 85 docs/modes.jpg
echo "wrote docs/modes.jpg"
