#!/usr/bin/env bash
# Write the small seed corpora of the three fuzz targets into fuzz/corpus/ (gitignored), from the
# example profiles and fixtures. Each text_reader seed starts with three option bytes, each multipart
# seed with two
# (see the targets' headers); json_body seeds are plain JSON bodies.
set -euo pipefail
cd "$(dirname "$0")"
root=..
c=corpus
mkdir -p "$c/text_reader" "$c/json_body" "$c/multipart" "$c/upload_reader" "$c/gzip_body"

# text_reader: <options byte><chunking byte><reading options byte><text>
seed() { # name, options byte (octal), chunking byte (octal), file with the text[, reading byte (octal)]
    { printf "\\$2\\$3\\${5:-000}"; cat "$4"; } >"$c/text_reader/$1"
}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
head -n 200 "$root/examples/profiles/sorel_profile_1.txt" >"$tmp/sorel1"
head -n 150 "$root/examples/profiles/sorel_profile_2_irregular.txt" >"$tmp/sorel2"
head -n 120 "$root/examples/profiles/synthetic_class_c.csv" >"$tmp/classc"
cp "$root/tests/fixtures/bump_profile_dx0.25_mm.csv" "$tmp/bump"
# One column of elevations (needs a spacing), semicolons with CRLF, tabs with comments.
awk 'NR > 1 { split($0, f, ","); print f[2] }' "$tmp/bump" >"$tmp/onecol"
awk 'NR == 1 { print "x;z\r"; next } { gsub(/,/, ";"); print $0 "\r" }' "$tmp/bump" >"$tmp/semicolon"
awk 'NR % 10 == 0 { print "# comment " NR } { print $1 "\t" $2 "  # tail" }' "$tmp/sorel1" >"$tmp/tabs"
seed sorel1 000 000 "$tmp/sorel1"
seed sorel1_chunked 000 007 "$tmp/sorel1"
seed sorel2 000 021 "$tmp/sorel2"
seed sorel2_spacing 001 000 "$tmp/sorel2"
seed classc_mm 010 003 "$tmp/classc"
seed bump_mm 010 000 "$tmp/bump"
seed onecol 001 005 "$tmp/onecol"
seed onecol_mm_start 031 000 "$tmp/onecol"
seed semicolon 010 002 "$tmp/semicolon"
seed tabs 000 377 "$tmp/tabs"
# Quoted fields, decimal commas (semicolons, tabs), extra columns chosen, gaps filled.
awk 'BEGIN { print "\"x\",\"z \"\"m\"\"\"" } { print "\"" $1 "\",\"" $2 "\"" }' "$tmp/sorel1" >"$tmp/quoted"
awk '{ gsub(/\./, ",", $1); gsub(/\./, ",", $2); print $1 ";" $2 }' "$tmp/sorel1" >"$tmp/decimal_semicolon"
awk '{ gsub(/\./, ",", $1); gsub(/\./, ",", $2); print $1 "\t" $2 }' "$tmp/sorel1" >"$tmp/decimal_tab"
awk 'BEGIN { print "x,speed_kmh,z,gps_lat" } { print $1 ",61.5," $2 ",46.05" }' "$tmp/sorel1" >"$tmp/extra"
awk 'NR % 7 == 0 { print $1 ","; next } NR % 11 == 0 { print $1 ",NaN"; next } { print $1 "," $2 }' "$tmp/sorel1" >"$tmp/gaps"
seed quoted 000 011 "$tmp/quoted"
seed decimal_semicolon 000 000 "$tmp/decimal_semicolon"
seed decimal_tab 000 004 "$tmp/decimal_tab" 002
seed extra_by_name 000 000 "$tmp/extra" 300
seed extra_by_index 000 000 "$tmp/extra" 100
seed gaps 000 006 "$tmp/gaps" 040
# Coordinates: by header (any case, quoted, decimal commas, a gap filled), and named (lat=, lon=4).
head -n 160 "$root/examples/profiles/geo_route.csv" >"$tmp/geo"
awk -F, 'NR == 2 { print "\"Station\";\"z\";\"LATITUDE\";\"Lng\""; next }
    NR > 2 { for (i = 1; i <= 4; i++) gsub(/\./, ",", $i); print $1 ";" $2 ";" (NR == 40 ? "" : $3) ";" $4 }' \
    "$tmp/geo" >"$tmp/geo_decimal"
seed geo 010 000 "$tmp/geo"
seed geo_chunked 010 013 "$tmp/geo"
seed geo_decimal_gap 010 000 "$tmp/geo_decimal" 040
seed geo_named 010 005 "$tmp/geo" 200

# json_body: an analysis request, a modes request, a response request.
elev=$(awk 'NR > 1 { split($0, f, ","); printf "%s%s", (NR > 2 ? "," : ""), f[2] }' "$tmp/bump")
printf '{"profile":{"elevations":[%s],"spacing_m":0.25,"units":"mm"}}' "$elev" >"$c/json_body/analysis"
printf '{"profile":{"elevations":[%s],"spacing_m":0.25,"units":"mm","start_m":10},"speeds_kmh":[25.6,120],"iri":{"segment_length_m":10},"psd":{"segment_length_m":8},"frequency":{"min_hz":0.5,"max_hz":30,"points":64,"scale":"log"},"vehicle":{"preset":"barbosa-2011"}}' "$elev" >"$c/json_body/analysis_options"
stations=$(awk 'NR > 1 && NR < 140 { printf "%s%s", (NR > 2 ? "," : ""), $1 }' "$tmp/sorel2")
elevs=$(awk 'NR > 1 && NR < 140 { printf "%s%s", (NR > 2 ? "," : ""), $2 }' "$tmp/sorel2")
printf '{"profile":{"tracks":[[%s],[%s]],"stations_m":[%s]}}' "$elevs" "$elevs" "$stations" >"$c/json_body/analysis_stations"
vehicle='{"body_mass_kg":750,"pitch_inertia_kg_m2":360,"cg_to_front_axle_m":1.0,"cg_to_rear_axle_m":1.4,"front":{"suspension_stiffness_n_m":18250,"suspension_damping_n_s_m":912.5,"unsprung_mass_kg":30,"tyre_stiffness_n_m":150000,"tyre_damping_n_s_m":0},"rear":{"suspension_stiffness_n_m":18250,"suspension_damping_n_s_m":912.5,"unsprung_mass_kg":30,"tyre_stiffness_n_m":150000}}'
printf '{"vehicle":%s}' "$vehicle" >"$c/json_body/modes"
printf '{}' >"$c/json_body/empty"
printf '{"vehicle":%s,"speeds_kmh":[25.6,80],"frequency":{"min_hz":0.1,"max_hz":40,"points":100,"scale":"linear"},"road":{"iso_class":"C"}}' "$vehicle" >"$c/json_body/response_class"
printf '{"speeds_kmh":[50],"road":{"gd_n0_m3":1e-4,"waviness":2.5}}' >"$c/json_body/response_model"

# multipart: <query byte><framing byte><multipart body, boundary FUZZ>
part() { # name, query byte (octal), framing byte (octal), profile file, options JSON or ''
    {
        printf "\\$2\\$3"
        printf -- '--FUZZ\r\nContent-Disposition: form-data; name="profile"; filename="p.txt"\r\nContent-Type: text/plain\r\n\r\n'
        cat "$4"
        printf '\r\n'
        if [ -n "$5" ]; then
            printf -- '--FUZZ\r\nContent-Disposition: form-data; name="options"\r\nContent-Type: application/json\r\n\r\n%s\r\n' "$5"
        fi
        printf -- '--FUZZ--\r\n'
    } >"$c/multipart/$1"
}
part sorel1 000 000 "$tmp/sorel1" ''
part sorel2_framed 000 023 "$tmp/sorel2" ''
part onecol 001 000 "$tmp/onecol" ''
part bump_options 002 005 "$tmp/bump" '{"speeds_kmh":[25.6],"iri":{"segment_length_m":10}}'
part classc 000 000 "$tmp/classc" '{"frequency":{"min_hz":1,"max_hz":20,"points":20,"scale":"log"}}'
# upload_reader: <options byte><chunking byte><ERD, OpenCRG or text upload>
useed() { # name, options byte (octal), chunking byte (octal), file
    { printf "\\$2\\$3"; cat "$4"; } >"$c/upload_reader/$1"
}
# ERD files cut to 120 samples (line 2's count with them); the handmade CRG as text, and as KRBI.
for f in sorel_profile_1_mm sorel_profile_1_two_tracks_in_ft; do
    awk 'NR == 2 { sub(/  2177,/, "   120,") } NR <= 126' "$root/tests/fixtures/$f.erd" >"$tmp/$f.erd"
done
python3 - "$root/tests/fixtures/handmade_straight.crg" "$tmp/handmade_krbi.crg" <<'PY'
import struct, sys
text = open(sys.argv[1], "rb").read()
head, _, data = text.partition(b"\n$$$$")
data = data.split(b"\n", 1)[1]
values = []
for line in data.decode().splitlines():
    if line.strip():
        values += [float("nan") if c.strip().startswith("*") else float(c)
                   for c in (line[i:i + 10] for i in range(0, len(line.rstrip()), 10))]
body = b"".join(struct.pack(">f", v) for v in values)
body += struct.pack(">f", float("nan")) * ((-len(body) % 80) // 4)
sep = b"$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$\n"
open(sys.argv[2], "wb").write(head.replace(b"#:LRFI", b"#:KRBI") + b"\n" + sep + body)
PY
useed erd_mm 000 000 "$tmp/sorel_profile_1_mm.erd"
useed erd_in_ft 000 011 "$tmp/sorel_profile_1_two_tracks_in_ft.erd"
useed crg_lrfi 000 000 "$root/tests/fixtures/handmade_straight.crg"
useed crg_lrfi_v 002 005 "$root/tests/fixtures/handmade_straight.crg"
useed crg_krbi 001 000 "$tmp/handmade_krbi.crg"
useed crg_krbi_v 003 017 "$tmp/handmade_krbi.crg"
useed text 000 000 "$tmp/sorel1"
# gzip_body: <form and mode byte><framing byte><position byte><body> (see the target's header):
# mode 1 bodies (gzipped by the target and compared with the plain answer), a real gzip stream sent
# as it is (mode 0), one to change a byte of (mode 2) and one to cut (mode 3).
gseed() { # name, form+mode byte (octal), framing byte (octal), position byte (octal), file
    { printf "\\$2\\$3\\$4"; cat "$5"; } >"$c/gzip_body/$1"
}
tail -c +3 "$c/multipart/bump_options" >"$tmp/multipart_body"
gzip -9 -n -c "$tmp/sorel1" >"$tmp/sorel1.gz"
gzip -9 -n -c "$c/json_body/analysis" >"$tmp/analysis.gz"
gseed json_analysis 010 000 000 "$c/json_body/analysis"
gseed csv_sorel1 011 007 000 "$tmp/sorel1"
gseed erd_octet 012 000 000 "$tmp/sorel_profile_1_mm.erd"
gseed multipart 013 005 000 "$tmp/multipart_body"
gseed json_modes 014 000 000 "$c/json_body/modes"
gseed json_response 015 003 000 "$c/json_body/response_class"
gseed chart_csv 016 000 000 "$tmp/bump"
gseed csv_gz_raw 001 011 000 "$tmp/sorel1.gz"
gseed json_gz_raw 000 000 000 "$tmp/analysis.gz"
gseed csv_flipped 021 000 200 "$tmp/sorel1"
gseed json_cut 030 002 300 "$c/json_body/analysis"
echo "seeds: $(ls "$c/text_reader" | wc -l) text_reader, $(ls "$c/json_body" | wc -l) json_body, $(ls "$c/multipart" | wc -l) multipart, $(ls "$c/upload_reader" | wc -l) upload_reader, $(ls "$c/gzip_body" | wc -l) gzip_body"
