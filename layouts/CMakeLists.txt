# fovea_layouts (alias fovea::layouts) is defined here by the layouts issue: models and GLM only.
