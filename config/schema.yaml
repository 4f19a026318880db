$schema: "http://json-schema.org/draft-07/schema#"
description: shearjam study configuration
type: object
properties:
  initial_states:
    type: object
    properties:
      n: {type: integer, minimum: 1}
      phi:
        type: array
        minItems: 1
        items: {type: string, pattern: "^0\\.[0-9]+$"}
      seeds: {type: integer, minimum: 1}
      equil_sweeps: {type: integer, minimum: 0}
      sweeps: {type: integer, minimum: 1}
    required: [n, phi, seeds, equil_sweeps, sweeps]
    additionalProperties: false
required: [initial_states]
