name: unknown_field
parameters: { r: 0.05 }
branches:
  - name: main
    joints:
      - name: wheel
        type: continuous
        radius: r
