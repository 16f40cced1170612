"""A NIfTI volume to an MP4 of particles on one of its level sets, read with nibabel.

    python3 examples/nifti_to_mp4.py [SCAN.nii.gz] [--iso V] [--out movie.mp4] [--quick]

Without a file, a synthetic head-like volume (two nested ellipsoids with noise, anisotropic
voxels) is written first, so the example runs anywhere. The NIfTI affine becomes the volume's
spacing, origin and orientation; with no --iso, kinvis chooses the isovalue from the data.
"""

import argparse

import nibabel as nib
import numpy as np

import kinvis


def synthetic(path, n):
    spacing = (1.0, 1.0, 1.5)
    axes = [(np.arange(n) - n / 2) * s for s in spacing]
    x, y, z = np.meshgrid(*axes, indexing="ij")  # nibabel's [i, j, k] order
    r = np.sqrt((x / 0.8) ** 2 + y ** 2 + (z / 0.9) ** 2)
    scale = n / 2
    head = np.where(r < 0.85 * scale, 80, 0) + np.where(r < 0.7 * scale, 70, 0)
    noisy = head + np.random.default_rng(1).normal(0, 6, head.shape)
    nib.save(nib.Nifti1Image(np.clip(noisy, 0, 255).astype(np.uint8), np.diag([*spacing, 1.0])), path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scan", nargs="?")
    parser.add_argument("--iso", type=float)
    parser.add_argument("--out", default="kinvis-scan.mp4")
    parser.add_argument("--quick", action="store_true", help="small sizes (the test suite)")
    args = parser.parse_args()

    path = args.scan
    if path is None:
        path = args.out.rsplit(".", 1)[0] + "-synthetic.nii.gz"
        synthetic(path, 40 if args.quick else 128)
    volume = kinvis.interop.volume_from_nibabel(nib.load(path))
    print(volume, "values", volume.value_range)
    levels = {"iso": args.iso} if args.iso is not None else {}
    size = dict(width=256, height=192, particles=1500) if args.quick else dict(width=1024, height=768)
    kinvis.render_video(volume, args.out, frames=12 if args.quick else 150, camera="anterior",
                        progress=lambda done, total: print(f"\rframe {done}/{total}", end=""), **levels, **size)
    print("\nwrote", args.out)


if __name__ == "__main__":
    main()
