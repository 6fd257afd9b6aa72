// Draws the charts of a gazeflow report: every <div class="chart" data-chart="ID"> gets the
// Vega-Lite spec charts[ID] of the page's report-data, with the page's datasets (CSV text,
// parsed once by Vega's own reader). When all are drawn, <body data-charts> is "drawn" (or
// "failed"), which the Chromium check waits for.
"use strict";
(function () {
  const report = JSON.parse(document.getElementById("report-data").textContent);
  const datasets = {};
  for (const [name, d] of Object.entries(report.datasets))
    datasets[name] = vega.read(d.csv, { type: "csv", parse: d.parse });
  const charts = Array.from(document.querySelectorAll("div.chart[data-chart]"));
  const drawn = charts.map(el => {
    const spec = Object.assign({}, report.charts[el.dataset.chart], { datasets: datasets });
    return vegaEmbed(el, spec, { renderer: "canvas", actions: false }).then(
      () => { el.dataset.drawn = "yes"; },
      e => {
        el.dataset.drawn = "failed";
        el.textContent = "chart " + el.dataset.chart + " could not be drawn: " + e;
        console.error("chart " + el.dataset.chart + ": " + e);
        throw e;
      });
  });
  Promise.all(drawn).then(
    () => { document.body.dataset.charts = "drawn"; },
    () => { document.body.dataset.charts = "failed"; });
})();
