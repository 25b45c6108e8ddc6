# One rule per entry of config['figures'] and dimension: run its notebook, write its outputs,
# the executed notebook and the provenance. d = 2 rules are named after the entry (`fig3`),
# d = 3 rules get `_d3` (`fig3_d3`, outputs in figures/d3/). Resources come from the entry;
# simulations are separate jobs (dsmc.smk) whose result files are inputs of the entries that
# read them. Figures and tables are marked for `snakemake --report` (report_outputs in
# common.smk).
for _d in DIMS:
    for _name in entry_names(_d):
        _res = entry_resources(_name)
        _rule = rule_name(_name, _d)

        rule:
            name: _rule
            input:
                notebook=entry(_name)["notebook"],
                library=library_inputs(entry(_name)["notebook"]),
                extra=entry_extra_inputs(_name),
                dsmc=dsmc_inputs(_name, _d),
            output:
                *report_outputs(_name, _d),
                executed=executed_notebook(_name, _d),
                provenance=provenance(_name, _d),
            params:
                name=_name,
                rule=_rule,
                outputs=entry_outputs(_name, _d)[:-1],
                generated=entry_generated_inputs(_name),
                papermill=papermill_args(_name, _d),
                dim=_d,
                summary=parameter_summary(_name, _d),
            log:
                notebook=f"{LAYOUT[_d].results}/logs/notebooks/{_name}.ipynb",
            benchmark:
                f"{LAYOUT[_d].results}/benchmarks/{_name}.tsv"
            threads: _res["threads"]
            resources:
                mem_mb=_res["mem_mb"],
                runtime=_res["runtime"],
            shell:
                NOTEBOOK_COMMAND
