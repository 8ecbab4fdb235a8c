# fovea::layouts — filled by its issue.
