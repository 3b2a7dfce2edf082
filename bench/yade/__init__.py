"""lmpdem against YADE 2023.02a (bench/speed.md, bench/yade_writer.md)."""
