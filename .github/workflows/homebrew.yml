# The release's Homebrew publish job, which dist's release workflow calls
# (publish-jobs = ["./homebrew"] in dist-workspace.toml): dist's own job, plus the man page
# and the shell completions installed where Homebrew looks for them
# (.ci/homebrew-formula.sh; dist's formula leaves them in pkgshare). Written by hand, not
# by dist; .ci/release checks the script on the formula dist builds.
name: Publish the Homebrew formula

on:
  workflow_call:
    inputs:
      plan:
        required: true
        type: string

jobs:
  homebrew:
    runs-on: ubuntu-22.04
    env:
      PLAN: ${{ inputs.plan }}
      GITHUB_USER: "relief release"
      GITHUB_EMAIL: "release@relief-gl.invalid"
    if: ${{ !fromJson(inputs.plan).announcement_is_prerelease || fromJson(inputs.plan).publish_prereleases }}
    steps:
      - uses: actions/checkout@v6
        with:
          path: relief
          persist-credentials: false
      - uses: actions/checkout@v6
        with:
          path: tap
          persist-credentials: true
          repository: "relief-gl/homebrew-tap"
          token: ${{ secrets.HOMEBREW_TAP_TOKEN }}
      - name: Fetch the formula dist built
        uses: actions/download-artifact@v8
        with:
          pattern: artifacts-*
          path: tap/Formula/
          merge-multiple: true
      - name: Install the man page and completions, then commit
        working-directory: tap
        run: |
          git config --global user.name "${GITHUB_USER}"
          git config --global user.email "${GITHUB_EMAIL}"
          for release in $(echo "$PLAN" | jq --compact-output '.releases[] | select([.artifacts[] | endswith(".rb")] | any)'); do
            filename=$(echo "$release" | jq '.artifacts[] | select(endswith(".rb"))' --raw-output)
            name=$(echo "$filename" | sed "s/\.rb$//")
            version=$(echo "$release" | jq .app_version --raw-output)
            bash ../relief/.ci/homebrew-formula.sh "Formula/${filename}"
            export PATH="/home/linuxbrew/.linuxbrew/bin:$PATH"
            brew update
            brew style --except-cops FormulaAudit/Homepage,FormulaAudit/Desc,FormulaAuditStrict --fix "Formula/${filename}" || true
            git add "Formula/${filename}"
            git commit -m "${name} ${version}"
          done
          git push
