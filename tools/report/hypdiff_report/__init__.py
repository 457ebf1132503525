"""SPH-HYPDIFF's error-versus-runtime report (tools/report/report.py is its driver).

Laid out like the regression suites of the field (Athena++'s tst/regression): one small module
per test, each with

    plan(mode)      -> the test's runs (core.Run) for --mode quick|full|smoke|issue
    analyse(res)    the test's own analysis of one finished run's dump, filling res (None where the
                    RESULT line is the whole measurement: slab, ring, pulse, hydrostatic)
    section(rep)    the test's section of the report: Markdown and figures (markdown.Report)

and tag(params), npart(params), cost(params), HEADLINE for the bookkeeping; and a shared core:

    core.py         tests, variants, Run, the example inputs' defaults, provenance, numerics, dumps
    runner.py       command lines, one run (with --reuse), the log parser, the queue, results.json/csv
    markdown.py     the Report: selection, tables, figures, header, failed runs, reproduce
    diffusion.py    what ring and pulse share: neighbour set, parabolic courant scan and baseline
"""
