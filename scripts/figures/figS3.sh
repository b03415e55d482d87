#!/usr/bin/env bash
# Fig. S3 and Table S5: the three cost models, with non-amputee and replacement levels.
source "$(dirname "$0")/_common.sh"
sweep figS3; sweep figS3-non-amputee
"$gaitopt" plot --figure s3 --sweep results/figS3 --non-amputee results/figS3-non-amputee --out results/figures
"$gaitopt" plot --figure table-s5 --sweep results/figS3 --non-amputee results/figS3-non-amputee --out results/figures
echo "Fig. S3 and Table S5: results/figures/s3.*, table-s5.md, table-s5.csv"
