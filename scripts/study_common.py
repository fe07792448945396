"""What the study scripts share: their command line's common flags."""
import argparse


def parser(doc, shape="hand", seeds=3, out="out/study"):
    """An ArgumentParser with --binary, --shape, --seeds (seeds 1..SEEDS) and --out."""
    p = argparse.ArgumentParser(description=doc,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--binary", default="build/bin/swarmbuild")
    p.add_argument("--shape", default=shape)
    p.add_argument("--seeds", type=int, default=seeds, help="seeds 1..SEEDS")
    p.add_argument("--out", default=out)
    return p
