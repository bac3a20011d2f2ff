"""CLI command ``geoswim bench [--quick] [--json]``: the benchmarks of :mod:`geoswim.bench`."""

from __future__ import annotations

import typer

from geoswim.cli._common import emit_json

__all__ = ["register"]


def register(app: typer.Typer, magnetic_app: typer.Typer) -> None:
    @app.command("compile")
    def compile_cmd(
        kernel: list[str] | None = typer.Option(
            None,
            "--kernel",
            help="compile only these (repeatable): magnetic_dp8, magnetic_dp5, "
            "magnetic_dp8_chain, magnetic_dp5_chain, reconstruct_spatial, reconstruct_planar",
        ),
        json_out: bool = typer.Option(False, "--json", help="print JSON"),
    ) -> None:
        """Compile the numba kernels into numba's cache once (after installing), so that no
        first simulation waits for them (magnetic_dp8 is the one a two-link `geoswim magnetic
        simulate` needs)."""
        from geoswim.bench import compile_kernels

        res = compile_kernels(kernel or None)
        if json_out:
            emit_json(res)
        else:
            for name, s in res.items():
                print(f"{name}: {s:.2f} s")

    @app.command("bench")
    def bench_cmd(
        quick: bool = typer.Option(False, "--quick", help="CI-sized cases"),
        json_out: bool = typer.Option(False, "--json", help="print JSON instead of a table"),
        case: list[str] | None = typer.Option(
            None,
            "--case",
            help="run only these cases (repeatable): magnetic_single, "
            "magnetic_batch, translation_3d",
        ),
        compile_cost: bool = typer.Option(
            True, "--compile/--no-compile", help="measure the first-call (compile) cost"
        ),
        memory: bool = typer.Option(
            True, "--memory/--no-memory", help="measure the peak memory of a scalar sweep"
        ),
    ) -> None:
        """Time geoswim's kernels against SciPy solve_ivp (DOP853), errors beside speedups."""
        from geoswim.bench import run_all, table

        res = run_all(quick=quick, compile=compile_cost, cases=case or None, memory=memory)
        if json_out:
            emit_json(res)
        else:
            print(table(res))
