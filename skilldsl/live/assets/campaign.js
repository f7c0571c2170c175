// A campaign as it runs (skilldsl eval --live): per campaign the episodes done, the rates so far (the
// campaign's own tables) and the failures as they come, each linking to its replay when it was recorded.
// Every message of the page's server carries the whole state; the page draws it.
"use strict";

const token = new URLSearchParams(location.search).get("token") || "";
let ended = false;

function element(tag, attributes, text) {
  const node = document.createElement(tag);
  for (const [name, value] of Object.entries(attributes || {})) node.setAttribute(name, value);
  if (text !== undefined) node.textContent = text;
  return node;
}

function drawCampaign(campaign) {
  const section = element("section", {class: "campaign", "data-name": campaign.name});
  section.append(element("h2", {}, `${campaign.name}: ${campaign.description}`));
  const share = campaign.total ? campaign.done / campaign.total : 0;
  const bar = element("div", {class: "progress"});
  const filled = element("div");
  filled.style.width = `${(100 * share).toFixed(1)}%`;
  bar.append(filled);
  const rate = campaign.done ? ` (${(100 * campaign.succeeded / campaign.done).toFixed(0)}% so far)` : "";
  section.append(bar, element("div", {class: "counts", "data-done": campaign.done, "data-total": campaign.total,
                                      "data-succeeded": campaign.succeeded, "data-errors": campaign.errors},
    `${campaign.done} of ${campaign.total} episodes done, ${campaign.succeeded} succeeded${rate}` +
    (campaign.errors ? `, ${campaign.errors} raised or crashed` : "")));
  const report = element("div", {class: "report"});
  report.innerHTML = campaign.report;   // made by the server from the campaign's own markdown, escaped there
  section.append(report);
  section.append(element("h3", {}, campaign.failures.length ? "Failures" : "No failure so far"));
  const list = element("ol", {class: "failures"});
  for (const failure of campaign.failures) {
    const item = element("li", {class: failure.error ? "error" : "", "data-index": failure.index},
                         `${failure.label}: ${failure.reason} `);
    if (failure.replay) {
      item.append(element("a", {href: `${failure.replay}?token=${encodeURIComponent(token)}`, target: "_blank"},
                          "replay"));
    }
    list.append(item);
  }
  section.append(list);
  return section;
}

function draw(state) {
  document.getElementById("title").textContent = state.title;
  ended = state.ended;
  document.getElementById("state").textContent = state.ended ? "finished: the report links the recordings" : "running";
  document.body.dataset.state = state.ended ? "finished" : "running";
  document.getElementById("campaigns").replaceChildren(...state.campaigns.map(drawCampaign));
}

const socket = new WebSocket(`ws://${location.host}/ws?token=${encodeURIComponent(token)}`);
socket.addEventListener("message", (message) => {
  const received = JSON.parse(message.data);
  draw(received.type === "snapshot" ? received.data : received);
});
socket.addEventListener("close", () => {
  if (!ended) document.getElementById("state").textContent = "the connection to the campaign was lost";
});
