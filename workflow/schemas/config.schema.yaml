# JSON Schema of config/config.yaml, checked by `validate(config, ...)` at the top of the
# Snakefile (snakemake.utils.validate, jsonschema): a bad value stops the workflow before any
# job is planned, with the path of the offending key (e.g. instance['default_resources']
# ['runtime']). It fixes the structure and the types and ranges of the known keys; an entry's
# `params` (the notebook's papermill parameters) and a campaign's `run` (the engine's keywords)
# may carry any further key. No `default`s here: validation never changes the config.
$schema: "https://json-schema.org/draft/2020-12/schema"
description: the workflow's configuration (config/config.yaml)
type: object
additionalProperties: false
required: [targets, dim, dimensions, dsmc_set, default_resources, figures, dsmc_campaigns]
properties:
  targets:
    description: the entries of `figures` that `rule all` builds
    type: array
    items: {type: string}
    uniqueItems: true
  dim:
    description: the dimension `rule all` builds (`--config dim=3`)
    enum: [2, 3]
  dsmc_set:
    description: which parameter set of the simulation campaigns runs
    enum: [ci, reference]
  default_resources: {$ref: "#/$defs/resources", required: [threads, mem_mb, runtime]}
  dimensions:
    description: one overlay per dimension (workflow/scripts/dimension.py, apply_overlay)
    type: object
    propertyNames: {enum: [2, 3]}
    minProperties: 2
    additionalProperties: {$ref: "#/$defs/overlay"}
  figures:
    description: one entry per notebook run (several entries may name the same notebook)
    type: object
    minProperties: 1
    additionalProperties: {$ref: "#/$defs/entry"}
  dsmc_campaigns:
    description: the simulation campaigns (deltamix.dsmc.campaigns)
    type: object
    additionalProperties: {$ref: "#/$defs/campaign"}

$defs:
  resources:
    type: object
    additionalProperties: false
    properties:
      threads: {type: integer, minimum: 1}
      mem_mb: {type: integer, minimum: 1}
      runtime: {description: minutes, type: number, exclusiveMinimum: 0}

  overlay:
    type: object
    additionalProperties: false
    required: [figures, results, rule_suffix, build, params, run]
    properties:
      figures: {description: folder of the curated outputs, type: string, minLength: 1}
      results: {description: folder of everything else, type: string, minLength: 1}
      rule_suffix: {type: string, pattern: "^(_[A-Za-z0-9]+)?$"}
      build: {enum: [all, dimension-dependent]}
      params:
        description: entry parameters replaced in every entry that has them
        $ref: "#/$defs/params"
      run:
        description: keywords set in the run of every campaign parameter set
        $ref: "#/$defs/run"

  entry:
    type: object
    additionalProperties: false
    required: [notebook, category, caption, outputs, params]
    properties:
      notebook: {type: string, pattern: "^notebooks/[^/]+\\.ipynb$"}
      category: {enum: [paper figure, table, simulation, check]}
      caption: {type: string, minLength: 1}
      outputs:
        description: files the notebook writes, relative to figures/
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string, pattern: "^(?!/)(?!.*\\.\\./)[^ ]+\\.[A-Za-z0-9]+$"}
      params: {$ref: "#/$defs/params"}
      campaigns:
        type: array
        uniqueItems: true
        items: {type: string}
      dims:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [2, 3]}
      resources: {$ref: "#/$defs/resources"}
      extra_inputs:
        description: glob patterns relative to the repository
        type: array
        items: {type: string}

  # Parameters that several notebooks share; any other parameter is free.
  params:
    type: object
    additionalProperties: true
    properties:
      dim: {enum: [2, 3]}
      results_dir: {type: string}
      reference_dir: {type: string}
      dps: {type: integer, minimum: 15}
      seed: {type: integer, minimum: 0}
      x1: {$ref: "#/$defs/fraction"}
      mass_ratio: {$ref: "#/$defs/positive"}
      diameter_ratio: {$ref: "#/$defs/positive"}
      alpha: {$ref: "#/$defs/restitution"}
      alphas: {type: array, minItems: 1, items: {$ref: "#/$defs/restitution"}}
      n_grid: {type: integer, minimum: 2}
      n_k: {type: integer, minimum: 2}
      n_alpha: {type: integer, minimum: 2}
      fixed: {$ref: "#/$defs/fixed"}
      alpha12_rule: {enum: [mean, null]}
      mixtures: {type: object, additionalProperties: {$ref: "#/$defs/mixture"}}
      mode_systems:
        description: mixtures without restitution (alpha from the measurement), e.g. the modes campaign's
        type: object
        additionalProperties: {$ref: "#/$defs/fixed"}
      sonine_path: {enum: [quadrature, fast]}
      exclusion: {description: mean free paths left out at each wall, type: number, minimum: 0}

  # A mixture swept in alpha (deltamix.segregation.mixture_grid's names)
  mixture:
    type: object
    additionalProperties: false
    required: [fixed, alpha]
    properties:
      fixed: {$ref: "#/$defs/fixed"}
      alpha: {enum: [alpha, alpha11, alpha22, alpha12]}
      alpha12_rule: {enum: [mean, null]}
  fixed:
    type: object
    additionalProperties: false
    properties:
      x1: {$ref: "#/$defs/fraction"}
      mass_ratio: {$ref: "#/$defs/positive"}
      diameter_ratio: {$ref: "#/$defs/positive"}
      alpha: {$ref: "#/$defs/restitution"}
      alpha11: {$ref: "#/$defs/restitution"}
      alpha22: {$ref: "#/$defs/restitution"}
      alpha12: {$ref: "#/$defs/restitution"}
  fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
  positive: {type: number, exclusiveMinimum: 0}
  restitution: {description: a coefficient of restitution, type: number, minimum: 0, maximum: 1}

  campaign:
    type: object
    additionalProperties: false
    required: [engine, description, mixtures, sets]
    properties:
      engine: {description: a key of deltamix.dsmc.campaigns.ENGINES, type: string}
      description: {type: string}
      mixtures:
        type: object
        minProperties: 1
        additionalProperties: {$ref: "#/$defs/mixture"}
      sets:
        type: object
        minProperties: 1
        propertyNames: {enum: [ci, reference]}
        additionalProperties: {$ref: "#/$defs/set"}
  set:
    type: object
    additionalProperties: false
    required: [run, seed]
    properties:
      alphas: {type: array, minItems: 1, items: {$ref: "#/$defs/restitution"}}
      points:
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [mixture, alpha]
          properties:
            mixture: {type: string}
            alpha: {$ref: "#/$defs/restitution"}
      run: {$ref: "#/$defs/run"}
      sizes: {type: array, minItems: 1, items: {$ref: "#/$defs/run"}}
      seed: {type: integer, minimum: 0}
      resources: {$ref: "#/$defs/resources"}
  # The engine's keywords (deltamix.dsmc.simulate_hss and the spatial engines); any other is free.
  run:
    type: object
    additionalProperties: true
    properties:
      dim: {enum: [2, 3]}
      n_particles: {type: integer, minimum: 2}
      n_replicas: {type: integer, minimum: 1}
      n_collisions_per_particle: {type: number, exclusiveMinimum: 0}
      run_time: {type: number, exclusiveMinimum: 0}
      tag: {type: string, pattern: "^[A-Za-z0-9_.]+$"}
