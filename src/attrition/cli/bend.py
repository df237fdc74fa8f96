"""Verbs of the bend stage (Eqs. 17-20, Fig. 3 of Lim & Wang 2005).

``attrition bend --developed results/conveying/developed_U20_e0.3_s1.nc --settings '<json>'
--out X.nc``
    the bend experiment from one developed state (:func:`attrition.bend.run.run_bend`); the
    settings hold ``dem.scene``, ``gas`` and ``bend``.
``attrition fit-bend results/dem/bend_*.nc --settings '{"bend": {"fit": ...}}' --out F.nc``
    Eq. 3 (and Gwyn) fitted to every bend run; D per restitution beside the paper's
    (--model, --confidence, --profile-threshold override the settings by hand).
``attrition plot-bend fig3 F.nc --settings '{"bend": {"figures": ...}}' --out fig3.png``
``attrition plot-bend gwyn-comparison-all F.nc --literature results/fits/literature.nc
--out gwyn_comparison_all.png``
``attrition animate results/bend/bend_U20_e0.3_s20051030.nc --settings '{"bend": {"figures":
...}}' --out bend_U20_e0.3.gif``
    a film of one bend: the particles below the wall coloured by speed, W'(t) beside them
    (:func:`attrition.figures.animation.write_gif`).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from attrition.bend.variants import VARIANTS
from attrition.cli.common import (
    add_config_source,
    add_fit_options,
    bounded,
    fit_settings_from_args,
    save_figure,
    section_from_args,
    settings_from_args,
)
from attrition.dem.scene import ContactLaw
from attrition.fitting.names import MODEL_EQUATIONS, MODEL_NAMES
from attrition.io.netcdf import read_dataset, write_dataset
from attrition.io.settings import BendFitSettings, FigureSettings


def _bend(args: argparse.Namespace) -> int:
    from attrition.bend.developed import read_developed
    from attrition.bend.run import BEND_EQUATIONS, run_bend  # the simulation: this verb only

    study = settings_from_args(args)
    settings = study.bend
    law = ContactLaw.from_settings(study.dem)
    developed = read_developed(args.developed, study.dem.scene, study.gas)
    print(
        f"bend: from {args.developed} (e = {developed.attrs['restitution']}, seed "
        f"{developed.attrs.get('seed')}), {settings.duration} s, impacts: {settings.impacts}, "
        f"pieces as {settings.fragments}, contact {law.label}",
        file=sys.stderr,
    )
    ds = run_bend(
        developed,
        settings,
        study.dem.scene,
        study.gas,
        time_step=args.time_step,
        variant=args.variant,
        law=law,
    )
    top = ds.sel(target="top")
    print(
        f"bend: {ds.attrs['wall_seconds']:.1f} s wall; W'(end) = "
        f"{float(ds.attrited_fraction[-1]):.4g}, {int(ds.pieces_formed[-1])} pieces "
        f"({int(ds.chipping_events[-1])} chips, {int(ds.fragmentation_events[-1])} "
        f"fragmentations); top wall: {int(top.impacts_logged)} impacts, "
        f"{int(top.impacts_above_chipping_speed)} at >= {settings.ghadiri.chipping_speed} m/s, "
        f"largest {float(top.largest_impact_speed):.3g} m/s; mass balance error "
        f"{ds.attrs['dem_mass_balance_error']:.2g}",
        file=sys.stderr,
    )
    write_dataset(
        ds,
        args.out,
        title=(
            f"Bend experiment: attrition at a wall imposed on developed conveying, e = "
            f"{ds.attrs['restitution']}, seed {ds.attrs['seed']}{ds.attrs['variant']}"
        ),
        config={
            "developed": str(args.developed),
            "developed_config_sha256": developed.attrs.get("config_sha256", ""),
            "dem": law.provenance(study.dem),
            "gas": study.gas,
            "bend": settings,
        },
        equations=BEND_EQUATIONS,
    )
    return 0


def fit_table(fits) -> str:
    """A plain-text table: D per restitution beside the paper's (the headline D_rise, then the
    short-time, full-run and free-plateau estimates), and each run's fits."""
    estimates = [n for n in ("D_rise", "D_short_time", "D", "D_free") if f"{n}_mean" in fits]
    lines = [
        f"{'e':>5} {'paper D':>9} "
        + " ".join(f"{name + ' mean':>17} {'seed std':>9}" for name in estimates)
        + f" {'D_rise comparison':>18} {'W_end mean':>11} {'D_rise half-dt change':>22}"
    ]
    for k, e in enumerate(fits.restitution.values):
        row = fits.isel(restitution=k)
        lines.append(
            f"{e:>5g} {float(row.paper_D):>9.3g} "
            + " ".join(
                f"{float(row[name + '_mean']):>17.4g} {float(row[name + '_seed_std']):>9.3g}"
                for name in estimates
            )
            + f" {float(row.D_rise_comparison):>18.4g}"
            f" {float(row.final_attrited_fraction_mean):>11.4g}"
            f" {float(row.D_rise_halfdt_relative_change):>22.3g}"
        )
    lines.append("")
    for i in range(fits.sizes["run"]):
        run = fits.isel(run=i)
        D = run.sel(parameter="D")
        status = "ok" if int(run.converged.sel(model="diffusion")) else "FAILED"
        lines.append(
            f"e = {float(run.run_restitution):g} seed {int(run.run_seed)}{run.run_variant.values}: "
            f"D = {float(D.value):.4g} ± {float(D.stderr):.2g} 1/s ({status}: "
            f"{run.message.sel(model='diffusion').values}); D_rise = {float(run.D_rise):.4g} "
            f"(to t = {float(run.D_rise_window_end):.3g} s), D_short_time = "
            f"{float(run.D_short_time):.4g} 1/s; W'(end) = "
            f"{float(run.final_attrited_fraction):.4g}, {int(run.pieces)} pieces, top wall "
            f"{int(run.top_wall_impacts_above_chipping)} of {int(run.top_wall_impacts)} impacts "
            f">= chipping speed, largest {float(run.top_wall_largest_impact_speed):.3g} m/s"
        )
    return "\n".join(lines)


def _fit_bend(args: argparse.Namespace) -> int:
    from attrition.bend.fits import fit_bend_runs, fit_options  # lmfit: here, not in bend

    options = fit_options(fit_settings_from_args(args, "bend.fit", BendFitSettings))
    models = options["models"]
    runs = [read_dataset(p) for p in args.inputs]
    fits = fit_bend_runs(runs, **options)
    print(fit_table(fits))
    write_dataset(
        fits,
        args.out,
        title="Attrition diffusivity D of the bend experiments (Eq. 3 fits) beside Fig. 3's",
        config={"inputs": [str(p) for p in args.inputs], **options},
        equations=(
            *(MODEL_EQUATIONS[m] for m in (*models, "short-time")),
            "Eq. 2 (W(x, t), against the simulated size distribution)",
        ),
    )
    return 0


def _plot_bend(args: argparse.Namespace) -> int:
    from attrition.figures import bend as figures

    fits = read_dataset(args.input)
    if args.figure == "fig3":
        figure = figures.figure_3(fits)
    elif args.figure == "size-distribution":
        figure = figures.size_distribution_figure(fits)
    else:
        if args.literature is None:
            raise ValueError("gwyn-comparison-all needs --literature results/fits/literature.nc")
        figure = figures.gwyn_comparison_all(read_dataset(args.literature), fits)
    save_figure(figure, args, "bend.figures")
    return 0


def _animate(args: argparse.Namespace) -> int:
    import time

    from attrition.figures.animation import write_gif

    bend = read_dataset(args.input)
    dpi = args.dpi or section_from_args(args, "bend.figures", FigureSettings).dpi
    start = time.perf_counter()
    path = write_gif(bend, args.out, dpi=dpi, fps=args.fps)
    print(
        f"animate: {bend.sizes['snapshot_time']} frames at {dpi} dpi, "
        f"{path.stat().st_size / 1e6:.2f} MB, {time.perf_counter() - start:.1f} s",
        file=sys.stderr,
    )
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    run = subparsers.add_parser(
        "bend", help="the bend experiment: a wall imposed on a developed state, Eqs. 19-20"
    )
    run.add_argument("--developed", type=Path, required=True, help="a file of `attrition develop`")
    add_config_source(run, "dem.scene, gas and bend")
    run.add_argument(
        "--time-step",
        type=bounded(float, "dem.scene.time_step"),
        default=None,
        help="DEM time step of the bend, s (default: the developed run's)",
    )
    run.add_argument(
        "--variant",
        choices=VARIANTS,
        default=None,
        help="label of the run for the fits (default: from the time step)",
    )
    run.add_argument("--out", type=Path, required=True, help="netCDF file to write")
    run.set_defaults(handler=_bend)

    fit = subparsers.add_parser(
        "fit-bend", help="fit Eq. 3 to every bend run; D per restitution beside the paper's"
    )
    fit.add_argument("inputs", type=Path, nargs="+", help="bend files of `attrition bend`")
    add_fit_options(
        fit, models=MODEL_NAMES, section="bend.fit", help="models to fit, diffusion required"
    )
    fit.add_argument("--out", type=Path, required=True, help="netCDF file to write")
    fit.set_defaults(handler=_fit_bend)

    plot = subparsers.add_parser(
        "plot-bend",
        help="draw Fig. 3, the size distributions against Eq. 2, or the bend runs' collapse "
        "beside the literature",
    )
    plot.add_argument("figure", choices=["fig3", "size-distribution", "gwyn-comparison-all"])
    plot.add_argument("input", type=Path, help="the bend fits file of `attrition fit-bend`")
    plot.add_argument(
        "--literature", type=Path, default=None, help="the literature fits (gwyn-comparison-all)"
    )
    plot.add_argument("--out", type=Path, required=True, help="PNG file to write")
    plot.add_argument(
        "--dpi",
        type=bounded(int, "bend.figures.dpi"),
        default=None,
        help="resolution (overrides the settings)",
    )
    add_config_source(plot, "bend.figures")
    plot.set_defaults(handler=_plot_bend)

    film = subparsers.add_parser(
        "animate",
        help="a GIF of one bend: the particles below the wall coloured by speed, W'(t) beside",
    )
    film.add_argument("input", type=Path, help="a bend file of `attrition bend`")
    film.add_argument("--out", type=Path, required=True, help="GIF file to write")
    film.add_argument(
        "--dpi",
        type=bounded(int, "bend.figures.dpi"),
        default=None,
        help="resolution (overrides the settings)",
    )
    film.add_argument("--fps", type=int, default=8, help="frames per second")
    add_config_source(film, "bend.figures")
    film.set_defaults(handler=_animate)
