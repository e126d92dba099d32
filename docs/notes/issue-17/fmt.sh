#!/bin/bash
perl -ne 'if (my @c = /^(\S+) (\S+) (\d+) a([\d.]+) +(\S+) +growth ([\d.]+) tris (\d+) \| octosort >2 ([\d.]+)% >8 ([\d.]+)% .*\|\| octosort >2 ([\d.]+)% .*tessellation >2 ([\d.]+)%/) { $c[0] =~ s#.*/##; printf "%-26s %-8s %4s a%-4s %-8s x%s | octo>2 %s >8 %s | order %s | tess %s\n", $c[0],$c[1],$c[2],$c[3],$c[4],$c[5],$c[7],$c[8],$c[9],$c[10] }' "$@"
