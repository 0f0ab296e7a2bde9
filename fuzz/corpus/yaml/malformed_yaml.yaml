name: broken
branches:
  - name: a
    joints: [ { name: wheel, type: continuous
